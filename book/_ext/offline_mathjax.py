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


#: The rules by which MathJax's NativeMML styles give the hidden MathML of the assistive
#: extension (for screen readers) its TeX web fonts, which the package does not ship: each
#: request was a 404 in the console (\mathbb, \mathcal, ...). The visible equations use STIX-Web.
TEX_WEB_FONT_RULES = (
    *(f'[class="MJX-tex-{v}"]' for v in ("oldstyle", "oldstyle-bold", "caligraphic", "caligraphic-bold")),
    *(f'[mathvariant="{v}"]' for v in ("double-struck", "script", "fraktur", "bold-script", "bold-fraktur")),
)


def _use_local(app, config) -> None:
    config.mathjax_path = "mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"
    config.mathjax2_config = {
        "HTML-CSS": {
            # the package ships the STIX-Web fonts only (as Jupyter's classic notebook uses them)
            "availableFonts": [], "webFont": "STIX-Web", "imageFont": None,
            # a displayed equation wider than the column breaks into lines instead of overflowing
            "linebreaks": {"automatic": True},
            # MathJax tests web fonts against a font loaded from about:blank, which Chromium
            # refuses with a console error; a local() source is the same empty font, without a request
            "styles": {"@font-face": {"font-family": "MathJax_Blank", "src": "local('MathJax_Blank')"}},
        },
        "NativeMML": {"styles": {rule: {"font-family": "inherit"} for rule in TEX_WEB_FONT_RULES}},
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
