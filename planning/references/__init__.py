r"""Exact or closed-form minimum times: the references every solver is judged by."""
