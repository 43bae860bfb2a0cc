"""One offline HTML page per executed notebook, exported by nbconvert.

:class:`PageExporter` is nbconvert's ``HTMLExporter`` configured for pages that open from
``file://`` without a network: the ``templates/page.html.j2`` child of the "lab" template
(no CDN script, code folded into ``<details>``, style sheet and slider script inline), images
embedded, maths typeset offline (:mod:`ridelib.report.mathsvg`) and the slider widgets
replaced by precomputed frames (:class:`ridelib.report.frames.SliderFramesPreprocessor`).
Two things keep the pages small: the figures the notebooks drew are re-encoded in a
256-colour palette (:class:`PaletteImagesPreprocessor`, about a third of the full-colour
size), and the style sheets nbconvert inlines into every page's head (about 0.26 MB, the same
on every page) go into one shared file ``static/page-<hash>.css`` that every page links
(:func:`shared_style`): the report is a folder, sent as a whole.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import re
from pathlib import Path

from jinja2 import pass_context
from nbconvert import HTMLExporter
from nbconvert.preprocessors import Preprocessor

from . import paths
from .frames import SliderFramesPreprocessor
from .mathsvg import PlainLatexPreprocessor, typeset_math

_NAV_START, _NAV_END = "<!--rl-nav-->", "<!--/rl-nav-->"
#: The folder of the report holding the shared style sheets (linked relatively).
STATIC = "static"
_HEAD_STYLE = re.compile(r"<style[^>]*>(.*?)</style>\s*", re.S)
_STYLE_LINK = re.compile(rf'<link rel="stylesheet" href="({STATIC}/page-[0-9a-f]+\.css)">')
_EXTERNAL = re.compile(
    r"""<(script|link|img|iframe|source|video|audio|embed)\b[^>]*?\b(src|href)\s*=\s*["']?"""
    r"""\s*(https?:)?//""", re.I)


class PageExporter(HTMLExporter):
    """nbconvert's HTML exporter with the report's template, filters and preprocessors."""

    def __init__(self, frames=None, notebook: str = "", **kw):
        super().__init__(
            template_name="lab", template_file="page.html.j2",
            extra_loaders=[paths.template_loader()], embed_images=True,
            exclude_input_prompt=True, exclude_output_prompt=True, **kw)
        self.register_preprocessor(PlainLatexPreprocessor(parent=self), enabled=True)
        self.register_preprocessor(PaletteImagesPreprocessor(parent=self), enabled=True)
        #: set per page (:func:`export_page`): one exporter compiles its templates once
        self.slider_frames = SliderFramesPreprocessor(frames=frames or {}, notebook=notebook,
                                                      parent=self)
        self.register_preprocessor(self.slider_frames, enabled=True)

    @pass_context
    def markdown2html(self, context, source):
        """Markdown cells as nbconvert renders them, their maths drawn by mathtext."""
        return typeset_math(super().markdown2html(context, source))

    def default_filters(self):
        yield from super().default_filters()
        yield ("typeset_math", typeset_math)


class PaletteImagesPreprocessor(Preprocessor):
    """Every PNG a cell output holds, re-encoded in a 256-colour palette
    (:func:`ridelib.figures.rendering.requantised_png`): the report's copy only, the notebook
    file keeps its own."""

    def preprocess_cell(self, cell, resources, index):
        from ..figures.rendering import requantised_png

        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" in data:
                png = base64.b64decode(data["image/png"])
                data["image/png"] = base64.b64encode(requantised_png(png)).decode("ascii")
        return cell, resources


def shared_style(page: str) -> tuple[str, str, str]:
    """Move the style sheets of ``page``'s head into one file: ``(page, file, css)``.

    The sheets are joined in their order (the cascade is unchanged) and replaced by one
    ``<link>`` to ``file`` = ``static/page-<sha256[:16]>.css`` (relative to the page), named
    by its content: pages exported by the same nbconvert and templates share it.
    """
    end = page.find("</head>")
    if end < 0:
        raise ValueError("a page without </head>")
    sheets = list(_HEAD_STYLE.finditer(page, 0, end))
    if not sheets:
        return page, "", ""
    css = "\n".join(m.group(1).strip() for m in sheets) + "\n"
    name = f"{STATIC}/page-{hashlib.sha256(css.encode()).hexdigest()[:16]}.css"
    parts, at = [], 0
    for k, m in enumerate(sheets):
        parts.append(page[at:m.start()])
        if k == 0:
            parts.append(f'<link rel="stylesheet" href="{name}">\n')
        at = m.end()
    return "".join(parts) + page[at:], name, css


def linked_styles(page: str) -> list[str]:
    """The shared style sheets (:func:`shared_style`) ``page`` links, relative paths."""
    return _STYLE_LINK.findall(page)


def write_page(folder, name: str, page: str) -> Path:
    """Write ``page`` as ``folder/name`` with its style sheets in ``folder/static/``."""
    folder = Path(folder)
    page, css_name, css = shared_style(page)
    if css_name:
        css_path = folder / css_name
        css_path.parent.mkdir(exist_ok=True)
        if not css_path.is_file():
            css_path.write_text(css, encoding="utf-8")
    path = folder / name
    path.write_text(page, encoding="utf-8")
    return path


def title(nb, fallback: str) -> str:
    """The first markdown heading of ``nb`` (its page title), else ``fallback``."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("#"):
                    return line.lstrip("#").strip() or fallback
    return fallback


def export_page(nb, stem: str, *, frames) -> str:
    """HTML of executed notebook ``nb`` (file stem ``stem``), its slider cells showing
    precomputed frames.

    ``frames`` maps figure name -> frames HTML (a :class:`ridelib.report.frames.Frames`); the
    slider figures registered for ``stem`` that no cell shows go at the end of the page under
    a heading. The navigation links are left empty (:func:`with_nav`).
    """
    exporter = _exporter()
    exporter.slider_frames.frames, exporter.slider_frames.notebook = frames, stem
    page, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": title(nb, stem)}})
    return page


@functools.cache
def _exporter() -> PageExporter:
    # compiling nbconvert's templates costs about 0.2 s an exporter; the pages are exported
    # one at a time in the report's main thread
    return PageExporter()


def with_nav(page: str, pages: list[tuple[str, str]], i: int, car: dict | None = None) -> str:
    """Set the previous | contents | next links of page ``i`` of ``pages`` (file, title) and
    the line naming the report's ``car`` (the summary's ``car`` section)."""
    nav = paths.render("nav.html.j2", prev=pages[i - 1] if i > 0 else None,
                       next=pages[i + 1] if i + 1 < len(pages) else None, car=car).strip()
    a, b = page.find(_NAV_START), page.find(_NAV_END)
    if a < 0 or b < 0:
        raise ValueError("page without the rl-nav markers of templates/page.html.j2")
    return page[:a + len(_NAV_START)] + nav + page[b:]


def external_references(page: str) -> list[str]:
    """Tags of ``page`` that would load something from a network (should be empty)."""
    hits = [m.group(0) for m in _EXTERNAL.finditer(page)]
    hits += re.findall(r"""import\(\s*["']https?://[^"']*""", page)
    hits += re.findall(r"""@import\s+(?:url\()?\s*["']?https?://[^"')]*""", page)
    hits += re.findall(r"""url\(\s*["']?https?://[^"')]*""", page)
    return hits
