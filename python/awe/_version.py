"""The package's version, from its installed metadata (a module of its own,
so that the sweep's tasks can read it without importing the package's top)."""

from importlib import metadata as _metadata

try:
    #: The package version (part of every sweep task's key).
    __version__ = _metadata.version("awe-altitude")
except _metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree without installing
    __version__ = "0+unknown"
