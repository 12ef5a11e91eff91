"""A griffe extension for the Python API chapter (mkdocs.yml).

Inspected at run time (the package's core is a native extension), a class
attribute such as a dataclass default (`what = "study"`) would show the
docstring of its value's type (`str(object='') -> str ...`). This drops
such borrowed docstrings, so an attribute is documented by its class's own
"Attributes" section or not at all.
"""

import inspect

import griffe


class DropBuiltinDocstrings(griffe.Extension):
    """Removes an inspected attribute's docstring that is its type's."""

    def on_attribute_instance(self, *, node, attr, **kwargs):
        obj = getattr(node, "obj", None)
        if attr.docstring is None or obj is None:
            return
        if attr.docstring.value.strip() == (inspect.getdoc(type(obj)) or "").strip():
            attr.docstring = None
