"""YAML loading that remembers where every mapping key and list item was written."""

from __future__ import annotations

import os
import stat

import yaml
from yaml.nodes import MappingNode, SequenceNode

from gearnet.errors import SpecError

try:
    from yaml import CSafeLoader as _Loader
except ImportError:  # PyYAML built without libyaml
    from yaml import SafeLoader as _Loader

_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_MERGE_TAG = "tag:yaml.org,2002:merge"
_MERGE = object()  # stands for '<<' in duplicate detection, distinct from a quoted "<<" key
MAX_FILE_BYTES = 10 * 1024 * 1024  # an input file larger than this is not a drivetrain
MAX_VALUES = 200_000  # mappings, lists and values of a file once its aliases are expanded
TOP = "<top>"  # the key of a problem with the file as a whole (it has no key of its own)


def _join(path, key):
    """The dotted path of `key` under `path`; a key holding spaces, dots, colons or quotes is
    written quoted (and cut), so that a message's key stays one readable token."""
    key = str(key)
    if len(key) > 60:
        key = key[:57] + "..."
    if not key or any(ch.isspace() or ch in ".:'\"" for ch in key):
        key = "'" + " ".join(key.replace("'", "").split()) + "'"
    return f"{path}.{key}" if path else key


class LocatedMap(dict):
    """A dict that knows its file, line and dotted path, and where each key was written."""

    def __init__(self, items=(), *, file=None, line=None, path=""):
        super().__init__(items)
        self.file = file
        self.line = line
        self.path = path
        self._where = {}

    def _set(self, key, value, where):
        self[key] = value
        self._where[key] = where

    def where(self, key):
        """(file, line, dotted_key) of `key`; a key not written anywhere gets the map's line."""
        return self._where.get(key) or (self.file, self.line, _join(self.path, key))

    def key_line(self, key):
        """1-based line where `key` is written (None for Python-built maps)."""
        return self.where(key)[1]

    def error(self, key, message):
        """A SpecError located at `key`."""
        return SpecError(message, *self.where(key))

    def error_here(self, message):
        """A SpecError located at this map."""
        return SpecError(message, self.file, self.line, self.path or None)


class LocatedList(list):
    """A list that knows its file, line and dotted path, and the line of each item."""

    def __init__(self, items=(), *, file=None, line=None, path=""):
        super().__init__(items)
        self.file = file
        self.line = line
        self.path = path
        self._lines = [None] * len(self)

    def _append(self, value, line):
        self.append(value)
        self._lines.append(line)

    def _written_line(self, index):
        return self._lines[index] if 0 <= index < len(self._lines) else None

    def where(self, index):
        """(file, line, dotted_key) of item `index`; unknown lines fall back to the list's."""
        if -len(self) <= index < 0:
            index += len(self)
        line = self._written_line(index)
        return self.file, line if line is not None else self.line, f"{self.path}[{index}]"

    def item_line(self, index):
        """1-based line where item `index` starts (None for Python-built lists)."""
        return self.where(index)[1]

    def error(self, index, message):
        """A SpecError located at item `index`."""
        return SpecError(message, *self.where(index))

    def error_here(self, message):
        """A SpecError located at this list."""
        return SpecError(message, self.file, self.line, self.path or None)


def _line(node):
    return node.start_mark.line + 1


class _Builder:
    """Turns a composed YAML node tree into Located containers with paths.

    Building from nodes (rather than hooking the constructor) gives every
    occurrence of an alias its own path, and leaves the nodes unmodified.
    """

    def __init__(self, loader, file, budget=MAX_VALUES, what="file"):
        self.loader = loader
        self.file = file
        self.active = set()
        self.budget = budget
        self.what = what

    def _spend(self, node, path):
        """Count one value built; a file whose aliases expand past the budget is refused (a
        "billion laughs" file is small and expands to 1e9 values)."""
        self.budget -= 1
        if self.budget < 0:
            raise SpecError(f"the {self.what} expands to more than {MAX_VALUES} values, the limit (aliases "
                            "repeating aliases?)", self.file, _line(node), path or TOP)

    def build(self, node, path):
        self._spend(node, path)
        if isinstance(node, MappingNode) and node.tag == _MAP_TAG:
            return self._map(node, path)
        if isinstance(node, SequenceNode) and node.tag == _SEQ_TAG:
            return self._seq(node, path)
        return self.loader.construct_object(node, deep=True)

    def _enter(self, node, path):
        if id(node) in self.active:
            raise SpecError("recursive alias is not supported", self.file, _line(node), path or TOP)
        self.active.add(id(node))

    def _map(self, node, path):
        self._enter(node, path)
        result = LocatedMap(file=self.file, line=_line(node), path=path)
        for key, (key_node, value_node) in self._pairs(node, path).items():
            dotted = _join(path, key)
            result._set(key, self.build(value_node, dotted), (self.file, _line(key_node), dotted))
        self.active.discard(id(node))
        return result

    def _seq(self, node, path):
        self._enter(node, path)
        result = LocatedList(file=self.file, line=_line(node), path=path)
        for i, item in enumerate(node.value):
            result._append(self.build(item, f"{path}[{i}]"), _line(item))
        self.active.discard(id(node))
        return result

    def _pairs(self, node, path):
        """key -> (key_node, value_node) with '<<' merges applied as SafeLoader does."""
        merged, explicit, first_line = {}, {}, {}
        for key_node, value_node in node.value:
            self._spend(key_node, path)
            if key_node.tag == _MERGE_TAG:
                key = _MERGE
                for source in self._merge_sources(value_node, path):
                    self._enter(source, path)
                    for k, pair in self._pairs(source, path).items():
                        merged.setdefault(k, pair)  # earlier sources win
                    self.active.discard(id(source))
            else:
                key = self._key(key_node, path)
                explicit[key] = (key_node, value_node)
            if key in first_line:
                name = "<<" if key is _MERGE else key
                raise SpecError(f"duplicate key (first at line {first_line[key]})",
                                self.file, _line(key_node), _join(path, name))
            first_line[key] = _line(key_node)
        merged.update(explicit)
        return merged

    def _merge_sources(self, node, path):
        if isinstance(node, MappingNode):
            return [node]
        if isinstance(node, SequenceNode) and all(isinstance(n, MappingNode) for n in node.value):
            return node.value
        raise SpecError("'<<' expects a mapping or a list of mappings",
                        self.file, _line(node), _join(path, "<<"))

    def _key(self, node, path):
        key = self.loader.construct_object(node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise SpecError("mapping key must be a scalar", self.file, _line(node), path or TOP) from None
        return key


def _one_line(text):
    return " ".join(str(text).split())


def _yaml_error(exc, file, text):
    if not isinstance(exc, yaml.MarkedYAMLError):
        return SpecError(_one_line(exc)[:200], file, 1, TOP)
    mark = exc.problem_mark or exc.context_mark
    message = exc.problem or exc.context or "invalid YAML"
    if exc.problem and exc.context:
        context = exc.context
        if exc.context_mark is not None and exc.context_mark.line != mark.line:
            context += f" at line {exc.context_mark.line + 1}"
        message += f" ({context})"
    return SpecError(_one_line(message)[:200], file, mark.line + 1 if mark else 1, _path_before_error(text))


def _path_before_error(text) -> str:
    """The dotted key of the mapping or list being read when the YAML parser stopped (the key of
    a syntax error), from the parser's events up to the error; TOP at the top of the file."""
    stack = []  # [kind, key or index, expecting a key]
    try:
        for event in yaml.parse(text, Loader=_Loader):
            top = stack[-1] if stack else None
            if isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                if stack:
                    stack.pop()
                _advance(stack[-1] if stack else None)
                continue
            if top is not None and top[0] == "map" and top[2]:
                top[1] = event.value if isinstance(event, yaml.ScalarEvent) else "?"
                top[2] = False
                if not isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                    continue
            if isinstance(event, yaml.MappingStartEvent):
                stack.append(["map", None, True])
            elif isinstance(event, yaml.SequenceStartEvent):
                stack.append(["seq", 0, False])
            elif isinstance(event, (yaml.ScalarEvent, yaml.AliasEvent)):
                _advance(top)
    except yaml.YAMLError:
        pass
    parts = []
    for kind, key, _expecting in stack:
        if kind == "map" and key is not None:  # inside its value, or just after it
            parts.append(f".{key}")
        elif kind == "seq":
            parts.append(f"[{key}]")
    path = "".join(parts).lstrip(".")
    return " ".join(path.split())[:120] or TOP


def _advance(top):
    """A value of the container `top` is complete: a mapping expects its next key, a list counts."""
    if top is None:
        return
    if top[0] == "map":
        top[2] = True
    else:
        top[1] += 1


def parse_yaml(text, file="<string>", what="file"):
    """Parse YAML text (str or bytes) like load_yaml; `file` names it in locations, `what` in the
    messages about its size ("the file expands to ...")."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        return None if node is None else _Builder(loader, file, what=what).build(node, "")
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, file, text) from None
    except RecursionError:  # nesting deeper than Python's stack (thousands of levels)
        raise SpecError(f"the {what} nests mappings or lists too deeply", file, 1, TOP) from None
    finally:
        loader.dispose()


def explicit_tag(text):
    """The first explicit YAML tag written in `text` ('!!set', '!foo'), else None; YAMLError on
    text that does not scan."""
    loader = _Loader(text)
    try:
        while loader.check_token():
            token = loader.get_token()
            if isinstance(token, yaml.TagToken):
                handle, suffix = token.value
                return f"{handle or ''}{suffix}"
        return None
    finally:
        loader.dispose()


def read_input_file(path, limit=MAX_FILE_BYTES, what="file") -> bytes:
    """The bytes of an input file: a regular file of at most `limit` bytes (never /dev/zero, a
    pipe or a folder), else a SpecError naming the file."""
    file = os.fspath(path)
    try:
        info = os.stat(file)
    except FileNotFoundError:
        raise SpecError("file not found", file=file) from None
    except OSError as exc:
        raise SpecError(_one_line(exc.strerror or exc), file=file) from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise SpecError(f"is {kind}: expected a {what}", file=file)
    if info.st_size > limit:
        raise SpecError(f"is {info.st_size / 1e6:.1f} MB, over the limit of {limit / 1e6:.0f} MB for a {what}",
                        file=file)
    try:
        with open(file, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise SpecError(_one_line(exc.strerror or exc), file=file) from None
    if len(data) > limit:
        raise SpecError(f"is over the limit of {limit / 1e6:.0f} MB for a {what}", file=file)
    return data


def load_yaml(path):
    """Read a YAML file with SafeLoader semantics into LocatedMap/LocatedList trees."""
    file = os.fspath(path)
    return parse_yaml(read_input_file(file, what="YAML file"), file)


def _wrap(obj, file, path):
    if isinstance(obj, (LocatedMap, LocatedList)):
        return obj
    if isinstance(obj, dict):
        result = LocatedMap(file=file, path=path)
        for key, value in obj.items():
            dotted = _join(path, key)
            result._set(key, _wrap(value, file, dotted), (file, None, dotted))
        return result
    if isinstance(obj, (list, tuple)):
        result = LocatedList(file=file, path=path)
        for i, item in enumerate(obj):
            result._append(_wrap(item, file, f"{path}[{i}]"), None)
        return result
    return obj


def located_from_python(obj, file="<dict>"):
    """Wrap plain dicts and lists (and tuples) recursively, with no line numbers.

    Already located containers are kept as they are, locations included.
    """
    return _wrap(obj, file, "")


def _copy(obj):
    if isinstance(obj, LocatedMap):
        result = LocatedMap(file=obj.file, line=obj.line, path=obj.path)
        for key, value in obj.items():
            result._set(key, _copy(value), obj.where(key))
        return result
    if isinstance(obj, LocatedList):
        result = LocatedList(file=obj.file, line=obj.line, path=obj.path)
        for i, item in enumerate(obj):
            result._append(_copy(item), obj._written_line(i))
        return result
    return obj


def deep_merge(base, override):
    """New map: override's keys replace base's, merging nested maps; lists are replaced whole.

    Every key keeps the location where it was written; the result itself is
    located where override is. Neither input is modified.
    """
    if not (isinstance(base, dict) and isinstance(override, dict)):
        raise TypeError("deep_merge expects two mappings")
    base = located_from_python(base)
    override = located_from_python(override)
    result = LocatedMap(file=override.file, line=override.line, path=override.path)
    for key, value in base.items():
        result._set(key, _copy(value), base.where(key))
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            value = deep_merge(base[key], value)
        else:
            value = _copy(value)
        result._set(key, value, override.where(key))
    return result
