r"""The Robotics 1 exam: problem data, one module per exercise, printed-value checks,
figures and Markdown."""
