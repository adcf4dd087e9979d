"""`gearnet schema [--library | --markdown] [-o PATH]`: the JSON Schema of an assembly file (of a
library file with --library), or docs/components.md (--markdown), generated from the component
registry. The committed docs/assembly.schema.json, docs/library.schema.json and docs/components.md
are its output (tests/unit/test_generated_docs.py keeps them current)."""
from __future__ import annotations

import sys
from pathlib import Path

from .common import UsageError


def add_parser(sub, common):
    s = sub.add_parser("schema", parents=[common],
                       help="JSON Schema of the assembly YAML (editor completion), or docs/components.md")
    what = s.add_mutually_exclusive_group()
    what.add_argument("--library", action="store_true", help="the schema of a library file (parts: {name: spec})")
    what.add_argument("--markdown", action="store_true", help="the components document (docs/components.md)")
    s.add_argument("-o", "--output", default=None, metavar="PATH", help="write to PATH instead of printing")
    s.set_defaults(func=run)


def render(library: bool = False, markdown: bool = False) -> str:
    """The text `gearnet schema` prints (ending in a newline)."""
    if markdown:
        from ..docgen.components_doc import components_markdown
        return components_markdown()
    from ..docgen.json_schema import assembly_schema, library_schema, schema_text
    return schema_text(library_schema() if library else assembly_schema())


def run(args):
    text = render(library=args.library, markdown=args.markdown)
    if args.output is None:
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    from ..files import atomic_path
    with atomic_path(out) as tmp:
        tmp.write_text(text, encoding="utf-8")
    from .stages import console_of
    console_of(args).info(f"wrote {out}")
    return 0
