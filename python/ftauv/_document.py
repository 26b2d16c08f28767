"""Attribute access to a native scenario or vehicle, by field path.

``s.disturbance.scale`` reads the field ``disturbance.scale``; ``s.disturbance.scale = 0.5``
sets it, checked at once (a ``ValueError`` names the field, and nothing changes).  A table
reads as a :class:`Section` (a live view: setting through it changes the owner); arrays read
as lists (copies: set the whole list, ``s.initial.r = [0, 0, 1]``, or one element by path,
``s["initial.r.2"] = 1``).  Keys that are not Python names (``scheme.finite-time``) are read
and set with ``s["scheme.finite-time.k1"]`` or ``s.scheme["finite-time"]``.
"""

from __future__ import annotations

from typing import Any, Dict, Iterator, Mapping, TypeVar

D = TypeVar("D", bound="Document")


class Section:
    """A live view of one table of a scenario or vehicle (``scenario.disturbance``)."""

    __slots__ = ("_owner", "_path")

    def __init__(self, owner: "Document", path: str) -> None:
        object.__setattr__(self, "_owner", owner)
        object.__setattr__(self, "_path", path)

    def _full(self, key: str) -> str:
        return f"{self._path}.{key}"

    def __getattr__(self, key: str) -> Any:
        if key.startswith("__"):
            raise AttributeError(key)
        try:
            return self._owner[self._full(key)]
        except ValueError as e:
            raise AttributeError(str(e)) from None

    def __setattr__(self, key: str, value: Any) -> None:
        self._owner[self._full(key)] = value

    def __getitem__(self, key: str) -> Any:
        return self._owner[self._full(key)]

    def __setitem__(self, key: str, value: Any) -> None:
        self._owner[self._full(key)] = value

    def to_dict(self) -> Dict[str, Any]:
        """The table's content as a dict (a copy)."""
        return self._owner._native.get(self._path)

    def keys(self) -> Iterator[str]:
        return iter(self.to_dict().keys())

    def __iter__(self) -> Iterator[str]:
        return self.keys()

    def __dir__(self) -> list:
        return list(self.to_dict().keys())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Section):
            return self.to_dict() == other.to_dict()
        return self.to_dict() == other

    def __repr__(self) -> str:
        return f"Section({self._path!r}, {self.to_dict()!r})"


class Document:
    """What a scenario and a vehicle share: field access by path, TOML, checks."""

    __slots__ = ("_native",)
    _native: Any

    def __getitem__(self, path: str) -> Any:
        v = self._native.get(path)
        return Section(self, path) if isinstance(v, dict) else v

    def __setitem__(self, path: str, value: Any) -> None:
        if isinstance(value, Section):
            value = value.to_dict()
        self._native.update({path: value})

    def __getattr__(self, key: str) -> Any:
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            return self[key]
        except ValueError as e:
            raise AttributeError(str(e)) from None

    def __setattr__(self, key: str, value: Any) -> None:
        if key.startswith("_"):
            object.__setattr__(self, key, value)
        else:
            self[key] = value

    def __dir__(self) -> list:
        return sorted(set(object.__dir__(self)) | set(self.to_dict().keys()))

    def update(self, changes: Dict[str, Any]) -> None:
        """Set several fields (``{"dt_s": 0.002, "duration_s": 50}``) checked together: on an
        error nothing changes.  ``changes`` must be a mapping (``TypeError`` otherwise)."""
        if not isinstance(changes, Mapping):
            raise TypeError(
                f"update() takes a mapping of field paths to values, e.g. {{'dt_s': 0.002}}, not {type(changes).__name__}"
            )
        for k in changes:
            if not isinstance(k, str):
                raise TypeError(f"update(): a field path is a str (e.g. 'limits.force_n'), not {type(k).__name__} {k!r}")
        self._native.update({k: (v.to_dict() if isinstance(v, Section) else v) for k, v in changes.items()})

    def to_dict(self) -> Dict[str, Any]:
        """Every field, as nested dicts and lists (a copy)."""
        return self._native.get("")

    def to_toml(self) -> str:
        """As TOML text (every field), the format of the command line's files."""
        return self._native.to_toml()

    def save(self, path: Any) -> None:
        """Write :meth:`to_toml` to ``path``."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.to_toml())

    def copy(self: D) -> D:
        """An independent copy."""
        return type(self)(self._native.copy())

    def __reduce__(self) -> Any:
        # pickled as its TOML (exact: every float written in shortest round-trip form)
        return (type(self).from_toml, (self.to_toml(),))  # type: ignore[attr-defined]

    def validate(self) -> None:
        """Check every field (every change is already checked)."""
        self._native.validate()

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and self._native == other._native  # type: ignore[attr-defined]

    def __hash__(self) -> int:  # mutable: not hashable
        raise TypeError(f"unhashable type: '{type(self).__name__}'")

    def __repr__(self) -> str:
        return repr(self._native)
