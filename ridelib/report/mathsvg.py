"""Offline maths: TeX drawn by matplotlib's mathtext into inline SVG images.

MathJax would need a network; mathtext covers the TeX the workbook uses. The page exporter
(:mod:`ridelib.report.pages`) passes every rendered markdown cell and LaTeX output (sympy)
through :func:`typeset_math`; :class:`PlainLatexPreprocessor` first drops the LaTeX outputs
mathtext cannot draw in favour of their plain-text version.
"""

from __future__ import annotations

import base64
import functools
import html
import io
import re

from nbconvert.preprocessors import Preprocessor

#: TeX that mathtext lacks, rewritten to what it has (pattern, replacement), in order.
_TEX_REWRITES = [
    # style and size switches: display style is what mathtext draws anyway
    (re.compile(r"\\(displaystyle|textstyle|limits|nolimits|tag\{[^}]*\})(?![A-Za-z])"), ""),
    (re.compile(r"\\(big|Big|bigg|Bigg)[lrm]?(?![A-Za-z])"), ""),
    # font commands on a single token without braces: \mathbf C -> \mathbf{C}
    (re.compile(r"\\(mathbf|mathrm|mathit|mathsf|mathtt|mathcal|mathbb|boldsymbol)"
                r"\s*(\\[A-Za-z]+|[A-Za-z0-9])"), r"\\\1{\2}"),
    (re.compile(r"\\tfrac(?![A-Za-z])"), r"\\frac"),
    (re.compile(r"\\[lr]vert(?![A-Za-z])"), "|"),
    (re.compile(r"\\[lr]Vert(?![A-Za-z])"), r"\\|"),
    (re.compile(r"\\le(?![A-Za-z])"), r"\\leq"),
    (re.compile(r"\\ge(?![A-Za-z])"), r"\\geq"),
]
_DISPLAY = r"\$\$(.+?)\$\$|\\\[(.+?)\\\]"
#: Inline maths may wrap onto the next line (as in Jupyter), but not across a blank line.
_INLINE = r"(?<![\\$])\$((?:[^$\n]|\n(?!\s*\n))+?)\$(?!\$)|\\\((.+?)\\\)"
#: Display or inline maths; groups: display $$ or \[, inline $ or \(.
MATH = re.compile(f"{_DISPLAY}|{_INLINE}", re.S)
#: Font size (pt) of display and inline maths.
SIZE_PT = {True: 14, False: 11}


def normalize_tex(tex: str) -> str:
    """``tex`` with whitespace collapsed and the :data:`_TEX_REWRITES` applied."""
    tex = " ".join(tex.split())
    for pattern, repl in _TEX_REWRITES:
        tex = pattern.sub(repl, tex)
    return tex.strip()


@functools.lru_cache(maxsize=4096)
def math_svg(tex: str, *, size_pt: float) -> tuple[str, float, float] | None:
    """``(data URI, height, depth)`` in pt of ``tex`` drawn by mathtext, or None if unsupported."""
    from matplotlib.figure import Figure
    from matplotlib.font_manager import FontProperties
    from matplotlib.mathtext import MathTextParser

    s = f"${normalize_tex(tex)}$"
    prop = FontProperties(size=size_pt)
    try:
        width, height, depth, _, _ = MathTextParser("path").parse(s, dpi=72, prop=prop)
        if not (width > 0 and height > 0):
            return None
        fig = Figure(figsize=(width / 72.0, height / 72.0))
        fig.text(0, depth / height, s, fontproperties=prop)
        buf = io.BytesIO()
        fig.savefig(buf, format="svg", metadata={"Date": None}, transparent=True)
    except Exception:  # anything mathtext cannot parse stays as TeX source
        return None
    svg = _compact_svg(buf.getvalue().decode("utf-8"))
    uri = "data:image/svg+xml;base64," + base64.b64encode(svg.encode("utf-8")).decode("ascii")
    return uri, height, depth


_SVG_NOISE = re.compile(r"<\?xml.*?\?>|<!DOCTYPE.*?>|<metadata>.*?</metadata>|<!--.*?-->", re.S)


def _compact_svg(svg: str) -> str:
    """matplotlib's SVG without what a browser does not draw (the XML declaration, doctype,
    RDF metadata and comments), its line breaks -- one per path command -- as single spaces
    and no spaces around path commands: about a third fewer bytes, the same picture."""
    svg = _SVG_NOISE.sub("", svg)
    svg = re.sub(r"\s*\n\s*", " ", svg)
    # path data needs no space around its command letters: "M 244 6509 L 5803" -> "M244 6509L5803"
    svg = re.sub(r'\bd="([^"]*)"',
                 lambda m: 'd="' + re.sub(r"\s*([A-Za-z])\s*", r"\1", m.group(1)) + '"', svg)
    return re.sub(r">\s+<", "><", svg).strip()


def _image(tex: str, display: bool) -> str:
    got = math_svg(tex, size_pt=SIZE_PT[display])
    if got is None:
        return f'<code class="rl-tex">{html.escape(tex)}</code>'
    uri, height, depth = got
    cls = "rl-math-display" if display else "rl-math"
    return (f'<img class="{cls}" alt="{html.escape(tex, quote=True)}" src="{uri}" '
            f'style="height:{height:.2f}pt;vertical-align:{-depth:.2f}pt">')


def _typeset_text(text: str) -> str:
    """HTML of plain ``text`` with its ``$...$`` / ``$$...$$`` maths as images."""
    out, pos = [], 0
    for m in MATH.finditer(text):
        out.append(html.escape(text[pos:m.start()], quote=False))
        d1, d2, i1, i2 = m.groups()
        if d1 is not None or d2 is not None:
            out.append(f'<span class="rl-display">{_image(d1 or d2, True)}</span>')
        else:
            out.append(_image(i1 or i2, False))
        pos = m.end()
    out.append(html.escape(text[pos:], quote=False))
    return "".join(out)


def typeset_math(fragment: str) -> str:
    """HTML ``fragment`` with the maths in its text (not in code, pre, script or style) drawn
    as inline SVG images; expressions mathtext cannot parse stay as TeX in a
    ``<code class="rl-tex">``."""
    if "$" not in fragment and "\\(" not in fragment and "\\[" not in fragment:
        return fragment
    from bs4 import BeautifulSoup, NavigableString

    soup = BeautifulSoup(fragment, "html.parser")
    for node in list(soup.descendants):
        if type(node) is not NavigableString or not MATH.search(node):  # not comments
            continue
        if node.find_parent(["code", "pre", "script", "style"]) is not None:
            continue
        node.replace_with(BeautifulSoup(_typeset_text(str(node)), "html.parser"))
    return str(soup)


class PlainLatexPreprocessor(Preprocessor):
    """Drop a LaTeX output (e.g. a sympy matrix) that mathtext cannot draw, in favour of its
    plain-text version (sympy's pretty print), which reads better than TeX source."""

    def preprocess_cell(self, cell, resources, index):
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/latex" not in data or "text/plain" not in data:
                continue
            maths = [next(g for g in m.groups() if g is not None)
                     for m in MATH.finditer(data["text/latex"])]
            if not maths or any(math_svg(m, size_pt=SIZE_PT[False]) is None for m in maths):
                del data["text/latex"]
        return cell, resources
