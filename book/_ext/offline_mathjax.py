"""Sphinx extension: serve MathJax from the built book, so its equations render offline.

Jupyter Book loads MathJax from a CDN by default. This copies the MathJax 2.7 that the
``jupyter-server-mathjax`` package ships into ``_static/mathjax`` of the HTML output and
points Sphinx at it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import jupyter_server_mathjax

STATIC = Path(jupyter_server_mathjax.__file__).parent / "static"


def _use_local(app, config) -> None:
    config.mathjax_path = "mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"
    config.mathjax2_config = {
        # the package ships the STIX-Web fonts only (as Jupyter's classic notebook uses them)
        "HTML-CSS": {"availableFonts": [], "webFont": "STIX-Web", "imageFont": None},
        # the classes that myst-nb marks for typesetting (its MathJax 3 setting, in MathJax 2's words)
        "tex2jax": {"processClass": "tex2jax_process|mathjax_process|math|output_area",
                    "ignoreClass": "tex2jax_ignore|mathjax_ignore"},
    }


def _copy(app, exception) -> None:
    if exception is None and app.builder.format == "html":
        shutil.copytree(STATIC, Path(app.outdir) / "_static" / "mathjax", dirs_exist_ok=True)


def setup(app):
    app.connect("config-inited", _use_local)
    app.connect("build-finished", _copy)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
