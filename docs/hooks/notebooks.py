"""MkDocs hook: the notebooks of `notebooks/` become pages `notebooks/<name>/` of the site.

The notebooks stay where the tests execute them (tests/e2e/test_notebooks.py); this adds them to
the site's files before mkdocs-jupyter renders them (stored as they are: the build executes
nothing).
"""
from __future__ import annotations

from pathlib import Path

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File

FOLDER = "notebooks"


@event_priority(100)  # before mkdocs-jupyter's on_files, which turns .ipynb files into pages
def on_files(files, config):
    root = Path(config["config_file_path"]).parent
    for notebook in sorted((root / FOLDER).glob("*.ipynb")):
        files.append(File(f"{FOLDER}/{notebook.name}", str(root), config["site_dir"],
                          config["use_directory_urls"]))
    return files
