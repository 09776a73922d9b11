"""Sphinx configuration of the flexdyn documentation site (``make docs``).

Sphinx because the package's docstrings are numpydoc (numpydoc renders them as
written), the theory notes and file formats are Markdown (MyST reads them
unchanged) and sphinx-gallery runs the tutorials at build time, so that every
figure and number on the site comes from the code being documented. The build
runs with warnings as errors (``-W``): a broken cross-reference fails it.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import flexdyn

os.environ.setdefault("MPLBACKEND", "Agg")
sys.path.insert(0, str(Path(__file__).parent))

project = "flexdyn"
author = "flexdyn developers"
copyright = "flexdyn developers; BSD-3-Clause"
release = version = flexdyn.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    # MathJax 3.2.2 from the package, copied into _static/mathjax: no CDN, math offline
    "sphinx-mathjax-offline",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "_generated", "tutorials/*.py", "tutorials/README.txt", "figures"]
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath", "amsmath"]
suppress_warnings = ["myst.xref_missing", "config.cache"]

autosummary_generate = True
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types
autodoc_default_options = {"members": True, "inherited-members": False}
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()  # tests/test_api_docs.py validates instead
mathjax_path = "mathjax/tex-chtml.js"  # relative to _static: the local copy, not a CDN

# No network at build time: intersphinx inventories are not fetched.
intersphinx_mapping: dict[str, tuple[str, str | None]] = {}

sphinx_gallery_conf = {
    "examples_dirs": ["tutorials"],
    "gallery_dirs": ["auto_tutorials"],
    "filename_pattern": r"/tutorial_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "reset_argv": lambda gallery_conf, script_vars: [],
    "matplotlib_animations": False,
    "within_subsection_order": "FileNameSortKey",
    # the execution-times page loads jQuery and DataTables from CDNs: not written
    "write_computation_times": False,
}

html_theme = "pydata_sphinx_theme"
html_title = f"flexdyn {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
html_static_path: list[str] = []

# ----------------------------------------------------------------------------- API pages
# The API reference is generated from flexdyn's own list of public names (flexdyn._WHERE),
# one page per room (docs/api_rooms.py: structures, Nastran, sensing, pitch loop, flight,
# spacecraft, robust, simulation, sweeps, ...), each with its orientation paragraph; every
# public name is documented once, where it is defined, so that the docstrings'
# cross-references to their home modules resolve (and a broken one fails -W). A name added
# to flexdyn.__all__ lands in its room at the next build.


def _defined_in(name: str, module: str) -> str:
    """The module that defines ``name`` (a constant re-exported by ``module`` is
    documented, with its ``#:`` comment, where it is assigned)."""
    import ast
    import importlib

    obj = getattr(flexdyn, name)
    home = getattr(obj, "__module__", None)
    if isinstance(home, str) and home.startswith("flexdyn") and hasattr(obj, "__qualname__"):
        return home
    source = Path(importlib.import_module(module).__file__ or "").read_text()
    for node in ast.parse(source).body:
        targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
        if isinstance(node, ast.Assign | ast.AnnAssign) and any(
            isinstance(t, ast.Name) and t.id == name for t in targets
        ):
            return module
        if (
            isinstance(node, ast.ImportFrom)
            and node.module
            and not node.level
            and any(a.name == name for a in node.names)
        ):
            return _defined_in(name, node.module)
    return module


def _write_api_pages() -> None:
    from api_rooms import ROOMS, by_room

    where = {name: _defined_in(name, module) for name, module in flexdyn._WHERE.items()}
    rooms = by_room(where)
    out = Path(__file__).parent / "api"
    out.mkdir(exist_ok=True)
    index = [
        "API reference",
        "=============",
        "",
        "Every name below is reached as ``flexdyn.<name>`` (``import flexdyn``: the",
        "namespace is flat); the reference groups the names by room, what they are for,",
        "and documents each where it is defined. Units are SI throughout: a parameter's",
        "description names its unit.",
        "",
        ".. toctree::",
        "   :maxdepth: 1",
        "",
    ]
    index += [f"   {room.slug}" for room in ROOMS]
    for room in ROOMS:
        names = sorted((n for mods in rooms[room.slug].values() for n in mods), key=str.lower)
        index += ["", room.title, "-" * len(room.title), "", room.orientation, ""]
        if not names:
            index += [f"No public name in this room yet ({', '.join(room.prefixes)}).", ""]
            continue
        index += [".. list-table::", "   :widths: 30 70", ""]
        for name in names:
            index += [f"   * - ``flexdyn.{name}``", f"     - :py:obj:`{where[name]}.{name}`"]
    (out / "index.rst").write_text("\n".join(index) + "\n")
    for room in ROOMS:
        lines = [room.title, "=" * len(room.title), "", room.orientation, ""]
        if not rooms[room.slug]:
            lines += [
                "No public name is in this room in this build: its names appear here",
                f"once ``flexdyn.__all__`` holds names from {', '.join(room.prefixes)}.",
                "",
            ]
        for module, names in sorted(rooms[room.slug].items()):
            lines += [
                f".. automodule:: {module}",
                f"   :members: {', '.join(names)}",
                "",
            ]
        (out / f"{room.slug}.rst").write_text("\n".join(lines) + "\n")


_write_api_pages()


def _write_cli_help() -> None:
    from flexdyn.app.cli import build_parser
    from flexdyn.app.commands.completion import _commands

    parser = build_parser()
    parts = []
    for name, (_, sub) in _commands(parser).items():
        parts += [f"### `flexdyn {name}`", "", "```text", sub.format_help().rstrip(), "```", ""]
    out = Path(__file__).parent / "_generated"
    out.mkdir(exist_ok=True)
    (out / "cli-help.md").write_text("\n".join(parts) + "\n")


_write_cli_help()


# The console blocks of the flight and robust pages, run at build time by the CLI itself: each
# command in its own process, started here and collected when sphinx reads the page that
# includes it, so the long ones (the robust margin across the flight, ~90 s of CPU) run
# beside the rest of the build instead of before it.
_GENERATED = Path(__file__).parent / "_generated"
_PENDING: dict[str, list[tuple[Path, str, object]]] = {}


def _start(page: str, name: str, argv: list[str], shown: str) -> None:
    import subprocess
    import sys

    proc = subprocess.Popen(
        [sys.executable, "-m", "flexdyn", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    _PENDING.setdefault(page, []).append((_GENERATED / name, shown, proc))


def _collect(page: str) -> None:
    for path, shown, proc in _PENDING.pop(page, []):
        out, err = proc.communicate()
        if proc.returncode != 0:
            raise RuntimeError(f"flexdyn {shown} exited {proc.returncode}: {err.strip()}")
        path.write_text(f"```console\n$ flexdyn {shown}\n{out.rstrip()}\n```\n")


def _start_console_blocks() -> None:
    import shlex

    from flexdyn.app.vehicle.load import embedded_path

    vehicle = _GENERATED / "booster_single_gyro.toml"
    text = embedded_path("booster_flight").read_text()
    vehicle.parent.mkdir(exist_ok=True)
    vehicle.write_text(text.replace('delay = "0.01 s"', 'delay = "0.01 s"\nblend = false'))
    table = embedded_path("booster_flight").parent / "booster_t80_modes.csv"
    (vehicle.parent / table.name).write_text(table.read_text())
    # three frozen times, each blended and with the first gyro alone: 5-17 s of CPU each,
    # 45 s in all under a load of 13 (60 s blended took 91 s before its pointwise D-G bounds
    # were proved optimal by a destabilising Delta instead of searched from every start)
    robust_flight = ["robust", "--blend", "both", "--times", "60", "80", "100"]
    robust_flight += ["--uncertain", "flight.attitude_gain=30%", "flight.normal_force=10%"]
    robust_flight += ["--max-points", "200", "--no-worst-case"]
    robust_hermes = ["robust", "hermes", "--inner-gain", "11.06"]
    robust_hermes += ["--uncertain", "structure.array.tip_damper=30%"]
    runs = {
        ("robust", "robust-flight.md"): robust_flight,
        ("robust", "robust-hermes.md"): robust_hermes,
        ("flight", "flight-output.md"): ["flight"],
        ("flight", "flight-single-gyro.md"): ["flight", str(vehicle), "--times", "100"],
        ("flight", "flight-dispersed.md"): ["flight", "--times", "100", "--dispersions", "3"],
        ("flight", "flight-sampled.md"): ["flight", "--sample-rate", "50"],
        ("flight", "design-filter-output.md"): ["design-filter"],
        ("flight", "design-filter-compare.md"): [
            "design-filter",
            "--compare",
            "--dispersions",
            "2",
            "--maxiter",
            "3",
        ],
    }
    for (page, name), argv in runs.items():
        shown = " ".join(shlex.quote(a) for a in argv).replace(str(vehicle), "single_gyro.toml")
        _start(page, name, argv, shown)


_start_console_blocks()


def _collect_on_read(app, docname, source) -> None:  # sphinx's source-read event
    _collect(docname)


def _collect_all(app, exception) -> None:  # build-finished: nothing left running
    for page in list(_PENDING):
        _collect(page)


def setup(app) -> None:
    app.connect("source-read", _collect_on_read)
    app.connect("build-finished", _collect_all)
