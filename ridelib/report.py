"""Offline HTML report: run every notebook headless, export self-contained pages.

``python -m ridelib report --out reports`` (``make report``) does, in a scratch folder next to
``reports/`` that replaces it only when everything succeeded:

1. the summary (``summary.json``, see :mod:`ridelib.summary`);
2. every ``notebooks/NN_topic.ipynb`` in file order through a fresh ``python3`` kernel
   (:mod:`nbclient`, working directory ``notebooks/``), unless its inputs are unchanged.
   The notebooks run one after another in a worker thread (each kernel is its own process)
   while the main thread draws the slider frames and figure files, so both cores work;
3. one page ``NN_topic.html`` per notebook: code folded into ``<details>``, figures inline
   (base64), maths typeset by matplotlib's mathtext into inline SVG, no script, style sheet or
   font from a network -- every page opens from ``file://`` offline.  The dead ipywidgets output
   of each ``rl.widgets.show("name")`` cell is replaced by precomputed frames of that slider
   figure (:mod:`ridelib.widgets` ``report_grid``) and a small inline slider that swaps them;
4. ``index.html``: the paper's title, links to the pages, figure → notebook map and the
   reproduction table (summary section ``claims``);
5. ``figures/<name>.png`` (200 dpi) and ``.pdf`` of every registered slider figure at its
   default slider values;
6. ``.build.json``: a hash of each notebook's inputs (the notebook, ``ridelib/**/*.py``,
   ``data/**``) so that an unchanged notebook is not executed again (``--force`` does).

``python -m ridelib execute`` (:func:`execute_in_place`) re-runs notebooks in place, top to
bottom, for committing them.
"""

from __future__ import annotations

import base64
import datetime as _dt
import hashlib
import html
import io
import json
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from ._io import atomic_write_text

#: Repository root (the folder holding ``ridelib/``, ``notebooks/`` and ``data/``).
REPO = Path(__file__).resolve().parent.parent
#: Default folder of the workbook's notebooks.
NOTEBOOK_DIR = REPO / "notebooks"
PAPER_TITLE = (
    "On experimental-analytical evaluation of passenger car ride quality subject to "
    "engine and road disturbances"
)
KERNEL_NAME = "python3"
#: Per-cell execution limit (s): the slowest cell of the workbook is well below this.
CELL_TIMEOUT_S = 300
#: Resolution of the precomputed slider frames: the inline static figures' 100 dpi, so a frame
#: looks like the figure above it; a 7 x 4 in frame is 700 x 400 px, about 25-50 kB as a
#: 256-colour PNG, so ~40 frames cost 1-2 MB per figure.
FRAME_DPI = 100
#: Resolution of the stand-alone figure files ``figures/<name>.png``.
FIGURE_DPI = 200
#: Above this total size (bytes) the build warns: frames are too many or too large.
SIZE_WARN_BYTES = 20_000_000
BUILD_SCHEMA = "ridelib.report/1"
#: Top-level entries of the report folder the build owns; anything else found in the previous
#: report folder (e.g. benchmark output) is carried over into the new one.
_OWNED = re.compile(r"^(index\.html|summary\.json|\.build\.json|figures|screenshots|.*\.html)$")
_SHOW_CALL = re.compile(r"""widgets\s*\.\s*show\(\s*["']([^"']+)["']""")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class NotebookError(RuntimeError):
    """A notebook failed to execute; the message names the notebook and the cell."""


# --------------------------------------------------------------------------- discovery, hashes


def notebooks(notebooks_dir=None) -> list[Path]:
    """The notebooks of ``notebooks_dir`` (default ``notebooks/``) in file (= reading) order."""
    nb_dir = Path(notebooks_dir) if notebooks_dir is not None else NOTEBOOK_DIR
    if not nb_dir.is_dir():
        raise ValueError(f"notebooks_dir={str(nb_dir)!r} is not a folder")
    return sorted(p for p in nb_dir.glob("*.ipynb") if not p.name.startswith("."))


def _code_and_data_digest(root=REPO) -> str:
    """Digest of everything a notebook's output can depend on besides the notebook itself:
    ``root/ridelib/**/*.py`` and every file below ``root/data/`` (names and contents)."""
    root = Path(root)
    h = hashlib.sha256()
    files = [p for p in (root / "ridelib").rglob("*.py") if "__pycache__" not in p.parts]
    data = root / "data"
    if data.is_dir():
        files += [p for p in data.rglob("*") if p.is_file()]
    for p in sorted(files):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def input_hash(notebook, code_digest: str | None = None) -> str:
    """Hash of a notebook's inputs: the file, ``ridelib/**/*.py`` and ``data/**``."""
    code_digest = code_digest or _code_and_data_digest()
    h = hashlib.sha256(Path(notebook).read_bytes())
    h.update(code_digest.encode())
    return h.hexdigest()


# --------------------------------------------------------------------------- execution


def execute(path, *, timeout: float = CELL_TIMEOUT_S, record_timing: bool = True,
            started=None):
    """Execute notebook ``path`` top to bottom in a fresh kernel; return the notebook node.

    The kernel runs in the notebook's folder. Any failure (an exception in a cell, a cell
    timeout, a dead kernel) raises :class:`NotebookError` naming the notebook, the cell index
    (0-based, as in ``nb.cells``) and the exception's last line. ``started(kernel_manager)``,
    if given, is called once the kernel runs (the report uses it to stop a build early).
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"notebook {str(path)!r} does not exist")
    nb = nbformat.read(path, as_version=4)
    current = {"index": None}

    def on_cell_start(cell, cell_index):
        current["index"] = cell_index

    def on_notebook_start(notebook):
        _slice_waits(client.kc)
        if started is not None:
            started(client.km)

    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name=KERNEL_NAME,
        resources={"metadata": {"path": str(path.parent.resolve())}},
        record_timing=record_timing,
        on_cell_start=on_cell_start,
        on_notebook_start=on_notebook_start,
        # the kernel's own log (e.g. "running over TCP without encryption" on every start) is
        # noise here: cell errors arrive as messages and are reported below
        extra_arguments=["--IPKernelApp.log_level=CRITICAL"],
    )
    try:
        client.execute()
    except CellExecutionError as exc:
        idx = current["index"]
        last = _last_line(exc.traceback) or f"{exc.ename}: {exc.evalue}"
        raise NotebookError(_cell_message(path, nb, idx, f"raised {last}")) from exc
    except Exception as exc:  # timeout, dead kernel, kernel that cannot start
        idx = current["index"]
        what = f"{type(exc).__name__}: {_last_line(str(exc))}"
        if idx is None:
            raise NotebookError(f"{path.name}: could not run ({what})") from exc
        raise NotebookError(_cell_message(path, nb, idx, f"failed with {what}")) from exc
    return nb


#: Longest single wait on a kernel channel (s); see :func:`_slice_waits`.
POLL_SLICE_S = 0.5


def _slice_waits(kc, step_s: float = POLL_SLICE_S) -> None:
    """Make the kernel client wait for shell and IOPub messages in short slices.

    nbclient waits for a cell's reply with one poll lasting the whole cell timeout. We saw
    (rarely, on a busy machine) that poll miss its wake-up and return only at the timeout, with
    the reply waiting all along: a 4 s notebook took 305 s and no error. Polling in slices of
    ``step_s`` bounds the cost of a missed wake-up; the overall timeouts are unchanged.
    """
    from queue import Empty

    for channel in (kc.shell_channel, kc.iopub_channel):
        original = channel.get_msg

        async def get_msg(timeout=None, _original=original):
            deadline = None if timeout is None else time.monotonic() + timeout
            while True:
                left = step_s if deadline is None else deadline - time.monotonic()
                try:
                    return await _original(timeout=max(0.0, min(step_s, left)))
                except Empty:
                    if deadline is not None and time.monotonic() >= deadline:
                        raise

        channel.get_msg = get_msg


def _last_line(text) -> str:
    if isinstance(text, list | tuple):
        text = "\n".join(text)
    lines = [ln.strip() for ln in _ANSI.sub("", str(text or "")).splitlines() if ln.strip()]
    return lines[-1] if lines else ""


def _cell_message(path: Path, nb, idx: int, what: str) -> str:
    cell = nb.cells[idx]
    first = next((ln for ln in cell.source.splitlines() if ln.strip()), "").strip()
    return f"{path.name}: cell {idx} {what}\n  (cell {idx} starts with: {first[:80]!r})"


def execute_in_place(paths=None, *, notebooks_dir=None) -> list[Path]:
    """Re-execute notebooks in place, in order (default: every notebook), for committing.

    Each notebook is written atomically only after it ran without error, with timing
    metadata and the ipywidgets state left out so that re-running an unchanged notebook
    gives a small diff (the widget state is a few hundred kB of slider models that are
    dead without a kernel anyway; the offline report replaces them by precomputed frames).
    """
    import nbformat

    paths = [Path(p) for p in paths] if paths else notebooks(notebooks_dir)
    for p in paths:
        if p.suffix != ".ipynb" or not p.is_file():
            raise ValueError(f"notebook {str(p)!r} is not an existing .ipynb file")
    t_all = time.perf_counter()
    for i, p in enumerate(paths, 1):
        print(f"[{i}/{len(paths)}] executing {p.name} ...", flush=True)
        t0 = time.perf_counter()
        nb = execute(p, record_timing=False)
        nb.metadata.pop("widgets", None)
        text = nbformat.writes(nb)
        atomic_write_text(p, text if text.endswith("\n") else text + "\n")  # as nbformat.write
        print(f"      {p.name} written in {time.perf_counter() - t0:.1f} s", flush=True)
    print(f"executed {len(paths)} notebook(s) in {time.perf_counter() - t_all:.1f} s")
    return paths


# --------------------------------------------------------------------------- figures, frames


def _png(fig, dpi: int, *, palette: bool) -> bytes:
    """PNG bytes of ``fig``; ``palette`` quantises to 256 colours (about 3x smaller)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    if not palette:
        return buf.getvalue()
    from PIL import Image

    img = Image.open(io.BytesIO(buf.getvalue())).convert("RGB")
    out = io.BytesIO()
    img.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(out, "PNG", optimize=True)
    return out.getvalue()


def _render(name: str, values: dict):
    import matplotlib.pyplot as plt

    from . import widgets

    try:
        fig, status = widgets.render(name, **values)
    except Exception as exc:
        raise NotebookError(f"slider figure {name!r} failed to draw at {values}: "
                            f"{type(exc).__name__}: {exc}") from exc
    return fig, status, plt


def write_figure_files(names, folder) -> list[Path]:
    """``folder/<name>.png`` (200 dpi) and ``.pdf`` of each slider figure at its defaults."""
    from . import widgets

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name in names:
        spec = widgets.get(name)
        fig, _status, plt = _render(name, spec.defaults())
        try:
            fig.savefig(folder / f"{name}.png", dpi=FIGURE_DPI, metadata={"Software": None})
            fig.savefig(folder / f"{name}.pdf", metadata={"Creator": None, "Producer": None,
                                                          "CreationDate": None})
        finally:
            plt.close(fig)
        written += [folder / f"{name}.png", folder / f"{name}.pdf"]
    return written


def _fmt_value(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _default_index(grid: list, start) -> int:
    """Index of the grid value equal (or, for numbers, nearest) to the slider's start."""
    if start in grid:
        return grid.index(start)
    try:
        return min(range(len(grid)), key=lambda i: abs(float(grid[i]) - float(start)))
    except (TypeError, ValueError):
        return 0


def frames_control(name: str, *, dpi: int = FRAME_DPI) -> str:
    """HTML (no external resources) showing slider figure ``name`` over its report grid.

    Every frame of ``spec.frames()`` is drawn by the registered draw function, stored as an
    inline PNG; one range input per slider key picks the frame (the grid is walked in
    ``itertools.product`` order, last key fastest) and shows the values and the draw
    function's status line.  Identical frames are stored once.
    """
    from . import widgets

    spec = widgets.get(name)
    keys = list(spec.report_grid)
    grids = [list(spec.report_grid[k]) for k in keys]
    if any(not g for g in grids):  # no keys at all is fine: one frame, no slider
        raise ValueError(f"slider figure {name!r} has an empty report_grid: {spec.report_grid}")
    t0 = time.perf_counter()
    images: list[str] = []
    seen: dict[bytes, int] = {}
    frame_image, frame_status = [], []
    for values in spec.frames():
        fig, status, plt = _render(name, values)
        try:
            png = _png(fig, dpi, palette=True)
        finally:
            plt.close(fig)
        digest = hashlib.sha256(png).digest()
        if digest not in seen:
            seen[digest] = len(images)
            images.append("data:image/png;base64," + base64.b64encode(png).decode("ascii"))
        frame_image.append(seen[digest])
        frame_status.append("" if status is None else str(status))
    start = [_default_index(g, spec.sliders[k].value) for k, g in zip(keys, grids, strict=True)]
    flat = 0
    for i, g in zip(start, grids, strict=True):
        flat = flat * len(g) + i
    data = {
        "name": name,
        "keys": keys,
        "sizes": [len(g) for g in grids],
        "values": [[_fmt_value(v) for v in g] for g in grids],
        "images": images,
        "frame_image": frame_image,
        "status": frame_status,
    }
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    rows = []
    for j, (k, g) in enumerate(zip(keys, grids, strict=True)):
        label = html.escape(spec.sliders[k].label or k)
        rows.append(
            f'<label class="rl-row"><span class="rl-label">{label}</span>'
            f'<input type="range" class="rl-slider" data-key="{html.escape(k)}" min="0" '
            f'max="{len(g) - 1}" step="1" value="{start[j]}" aria-label="{label}">'
            f'<output class="rl-value">{html.escape(_fmt_value(g[start[j]]))}</output></label>'
        )
    n = len(frame_image)
    seconds = time.perf_counter() - t0
    print(f"      frames {name}: {n} frames ({len(images)} distinct) in {seconds:.1f} s, "
          f"{sum(map(len, images)) / 1e6:.2f} MB", flush=True)
    e = html.escape(name)
    return (
        f'<div class="rl-frames" id="rl-frames-{e}" data-figure="{e}">'
        f'<p class="rl-note">Slider figure <code>{e}</code>: {n} frames '
        f"precomputed when this report was built (the same draw function as the live "
        f'slider <code>rl.widgets.show("{e}")</code> in Jupyter, which takes '
        f"any value).</p>{''.join(rows)}"
        f'<img class="rl-frame" alt="{e} frame" '
        f'src="{images[frame_image[flat]]}">'
        f'<div class="rl-status">{frame_status[flat]}</div>'
        f'<script type="application/json" class="rl-frames-data">{payload}</script></div>'
    )


# --------------------------------------------------------------------------- maths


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


def _normalize_tex(tex: str) -> str:
    tex = " ".join(tex.split())
    for pattern, repl in _TEX_REWRITES:
        tex = pattern.sub(repl, tex)
    return tex.strip()


_DISPLAY_MATH = re.compile(r"\$\$(.+?)\$\$|\\\[(.+?)\\\]", re.S)
#: Inline maths may wrap onto the next line (as in Jupyter), but not across a blank line.
_INLINE_MATH = re.compile(r"(?<![\\$])\$((?:[^$\n]|\n(?!\s*\n))+?)\$(?!\$)|\\\((.+?)\\\)")


def _math_svg(tex: str, *, size_pt: float) -> tuple[str, float, float] | None:
    """``(data URI, height, depth)`` in pt of ``tex`` drawn by mathtext, or None if unsupported."""
    from matplotlib.figure import Figure
    from matplotlib.font_manager import FontProperties
    from matplotlib.mathtext import MathTextParser

    s = f"${_normalize_tex(tex)}$"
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
    uri = "data:image/svg+xml;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
    return uri, height, depth


def _typeset_math(page: str) -> str:
    """Replace ``$...$`` / ``$$...$$`` in markdown cells and LaTeX outputs (sympy) by inline
    SVG images drawn by matplotlib's mathtext.

    MathJax would need a network; mathtext covers the TeX the workbook uses.  Expressions it
    cannot parse are left as TeX in a ``<code class="rl-tex">``.
    """
    from bs4 import BeautifulSoup, NavigableString

    soup = BeautifulSoup(page, "html.parser")
    cache: dict = {}

    def image(tex, display):
        key = (tex, display)
        if key not in cache:
            cache[key] = _math_svg(tex, size_pt=14 if display else 11)
        got = cache[key]
        if got is None:
            return f'<code class="rl-tex">{html.escape(tex)}</code>'
        uri, height, depth = got
        cls = "rl-math-display" if display else "rl-math"
        return (f'<img class="{cls}" alt="{html.escape(tex, quote=True)}" src="{uri}" '
                f'style="height:{height:.2f}pt;vertical-align:{-depth:.2f}pt">')

    def replace(text: str) -> str:
        out, pos = [], 0
        pattern = re.compile(f"{_DISPLAY_MATH.pattern}|{_INLINE_MATH.pattern}", re.S)
        for m in pattern.finditer(text):
            out.append(html.escape(text[pos:m.start()], quote=False))
            d1, d2, i1, i2 = m.groups()
            if d1 is not None or d2 is not None:
                out.append(f'<span class="rl-display">{image(d1 or d2, True)}</span>')
            else:
                out.append(image(i1 or i2, False))
            pos = m.end()
        out.append(html.escape(text[pos:], quote=False))
        return "".join(out)

    for cell in soup.select("div.jp-RenderedMarkdown, div.jp-RenderedLatex"):
        for node in list(cell.descendants):
            if not isinstance(node, NavigableString) or "$" not in node and "\\(" not in node \
                    and "\\[" not in node:
                continue
            if node.find_parent(["code", "pre", "script", "style"]) is not None:
                continue
            text = str(node)
            new = replace(text)
            if new != html.escape(text, quote=False):
                node.replace_with(BeautifulSoup(new, "html.parser"))
    return str(soup)


# --------------------------------------------------------------------------- HTML pages


_CSS = """
body.jp-Notebook main { max-width: 62rem; margin: 0 auto; }
.rl-nav { font: 14px sans-serif; margin: 0.8rem 0 1.2rem; color: #555; }
.rl-nav a { margin-right: 1.2rem; }
details.rl-code { margin: 0.2rem 0; }
details.rl-code > summary { cursor: pointer; color: #777; font: 12px monospace; }
.rl-frames { border: 1px solid #ddd; border-radius: 6px; padding: 0.6rem 0.8rem;
             margin: 0.6rem 0; font: 14px sans-serif; background: #fafafa; }
.rl-frames .rl-note { color: #666; font-size: 12px; margin: 0 0 0.4rem; }
.rl-frames .rl-row { display: flex; align-items: center; gap: 0.6rem; margin: 0.2rem 0; }
.rl-frames .rl-label { min-width: 12rem; }
.rl-frames input.rl-slider { flex: 1; max-width: 24rem; }
.rl-frames .rl-value { min-width: 5rem; font-weight: bold; }
.rl-frames img.rl-frame { display: block; max-width: 100%; margin-top: 0.4rem; }
.rl-frames .rl-status { margin-top: 0.3rem; }
.rl-display { display: block; text-align: center; margin: 0.6rem 0; }
code.rl-tex { color: #333; background: #f3f3f3; }
.rl-dead-widget { color: #777; font: 12px sans-serif; }
"""

_JS = """
(function () {
  function setup(root) {
    var data = JSON.parse(root.querySelector('script.rl-frames-data').textContent);
    var img = root.querySelector('img.rl-frame');
    var status = root.querySelector('.rl-status');
    var inputs = root.querySelectorAll('input.rl-slider');
    var outs = root.querySelectorAll('output.rl-value');
    function update() {
      var idx = 0;
      for (var i = 0; i < inputs.length; i++) {
        var v = parseInt(inputs[i].value, 10);
        idx = idx * data.sizes[i] + v;
        outs[i].textContent = data.values[i][v];
      }
      img.src = data.images[data.frame_image[idx]];
      status.innerHTML = data.status[idx];
      root.setAttribute('data-frame', String(idx));
    }
    for (var i = 0; i < inputs.length; i++) {
      inputs[i].addEventListener('input', update);
      inputs[i].addEventListener('change', update);
    }
    update();
  }
  var roots = document.querySelectorAll('.rl-frames');
  for (var i = 0; i < roots.length; i++) { setup(roots[i]); }
})();
"""

#: Child of nbconvert's "lab" template without any network resource: no require.js, MathJax,
#: mermaid or widget manager from a CDN; code inputs folded into <details>.
_TEMPLATE = (
    r"""{%- extends 'index.html.j2' -%}
{%- block html_head_js -%}{%- endblock html_head_js -%}
{% block jupyter_widgets %}{% endblock jupyter_widgets %}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{% block extra_css %}<style type="text/css">"""
    + _CSS
    + r"""</style>{% endblock extra_css %}
{% block input_group -%}
<details class="rl-code"><summary>code</summary>
{{ super() }}
</details>
{%- endblock input_group %}
{%- block data_widget_view scoped %}
<div class="rl-dead-widget jp-OutputArea-output">(interactive widget: live in Jupyter only)</div>
{%- endblock data_widget_view -%}
{%- block data_javascript scoped %}{%- endblock -%}
{% block footer_js %}<script>"""
    + _JS
    + r"""</script>{% endblock footer_js %}
"""
)

_NAV_START, _NAV_END = "<!--rl-nav-->", "<!--/rl-nav-->"
_EXTERNAL = re.compile(
    r"""<(script|link|img|iframe|source|video|audio|embed)\b[^>]*?\b(src|href)\s*=\s*["']?"""
    r"""\s*(https?:)?//""", re.I)


def external_references(page: str) -> list[str]:
    """Tags of ``page`` that would load something from a network (should be empty)."""
    hits = [m.group(0) for m in _EXTERNAL.finditer(page)]
    hits += re.findall(r"""import\(\s*["']https?://[^"']*""", page)
    hits += re.findall(r"""@import\s+(?:url\()?\s*["']?https?://[^"')]*""", page)
    hits += re.findall(r"""url\(\s*["']?https?://[^"')]*""", page)
    return hits


def _title(nb, fallback: str) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("#"):
                    return line.lstrip("#").strip() or fallback
    return fallback


def _exporter():
    import jinja2
    from nbconvert import HTMLExporter

    return HTMLExporter(
        template_name="lab",
        template_file="ridelib_report.html.j2",
        extra_loaders=[jinja2.DictLoader({"ridelib_report.html.j2": _TEMPLATE})],
        embed_images=True,
        exclude_input_prompt=True,
        exclude_output_prompt=True,
    )


def _shown_figures(source: str) -> list[str]:
    """Names in ``rl.widgets.show("name")`` calls of a code cell (commented lines ignored)."""
    code = "\n".join(ln.split("#", 1)[0] for ln in source.splitlines())
    return _SHOW_CALL.findall(code)


def export_page(nb, stem: str, *, frames: dict[str, str], registered: list[str]) -> str:
    """HTML of executed notebook ``nb`` with slider cells replaced by precomputed frames.

    ``frames`` maps figure name → frames HTML (filled on demand by the caller's cache through
    :func:`frames_control`); ``registered`` are the figures registered for this notebook, the
    ones no cell shows go at the end of the page under a heading.
    """
    import copy

    import nbformat

    from . import widgets

    known = widgets.registry()
    nb = copy.deepcopy(nb)
    nb.metadata.pop("widgets", None)  # widget state would pull the widget manager from a CDN
    shown = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        names = [n for n in _shown_figures(cell.source) if n in known]
        if not names:
            continue
        kept = [o for o in cell.get("outputs", [])
                if o.get("output_type") in ("stream", "error")
                or "application/vnd.jupyter.widget-view+json" not in o.get("data", {})]
        # text/plain repr of the VBox ("VBox(children=...)") is noise next to the frames
        kept = [o for o in kept if not (o.get("output_type") == "execute_result")]
        for name in names:
            kept.append(nbformat.v4.new_output(
                "display_data", data={"text/html": _frames(frames, name)}))
            shown.append(name)
        cell.outputs = kept
    _plain_when_untypesettable(nb)
    title = _title(nb, stem)
    page, _ = _exporter().from_notebook_node(nb, resources={"metadata": {"name": title}})
    extra = [
        f'<div class="jp-Cell jp-MarkdownCell"><h2 id="rl-slider-{html.escape(n)}">Slider figure '
        f"<code>{html.escape(n)}</code></h2>{_frames(frames, n)}</div>"
        for n in registered if n not in shown
    ]
    if extra:
        page = _insert_before_end(page, "\n".join(extra))
    page = _typeset_math(page)
    page = page.replace("<main>", f"<main>\n{_NAV_START}{_NAV_END}", 1)
    return page


def _plain_when_untypesettable(nb) -> None:
    """Drop a LaTeX output (e.g. a sympy matrix) that mathtext cannot draw, in favour of its
    plain-text version (sympy's pretty print), which reads better than TeX source."""
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/latex" not in data or "text/plain" not in data:
                continue
            text = data["text/latex"]
            maths = [a or b or c or d for a, b, c, d in
                     re.findall(f"{_DISPLAY_MATH.pattern}|{_INLINE_MATH.pattern}", text, re.S)]
            if not maths or any(_math_svg(m, size_pt=11) is None for m in maths):
                del data["text/latex"]


def _frames(cache: dict, name: str) -> str:
    if name not in cache:
        cache[name] = frames_control(name)
    return cache[name]


def _insert_before_end(page: str, fragment: str) -> str:
    for tag in ("</main>", "</body>"):
        i = page.rfind(tag)
        if i >= 0:
            return page[:i] + fragment + "\n" + page[i:]
    return page + fragment


def _with_nav(page: str, pages: list[tuple[str, str]], i: int) -> str:
    """Set the previous | contents | next links of page ``i`` (kept between markers)."""
    links = []
    if i > 0:
        links.append(f'<a href="{pages[i - 1][0]}">&larr; {html.escape(pages[i - 1][1])}</a>')
    links.append('<a href="index.html">contents</a>')
    if i + 1 < len(pages):
        links.append(f'<a href="{pages[i + 1][0]}">{html.escape(pages[i + 1][1])} &rarr;</a>')
    nav = f'{_NAV_START}<nav class="rl-nav">{" ".join(links)}</nav>{_NAV_END}'
    a, b = page.find(_NAV_START), page.find(_NAV_END)
    if a < 0 or b < 0:
        return page.replace("<main>", f"<main>\n{nav}", 1)
    return page[:a] + nav + page[b + len(_NAV_END):]


# --------------------------------------------------------------------------- index page


def _claims(doc: dict) -> list[dict]:
    """The reproduction table of summary section ``claims`` (list of dicts with ``id``)."""
    sec = doc.get("claims")
    if isinstance(sec, dict):
        cands = [sec.get("claims"), sec.get("items"), *sec.values()]
        sec = next((c for c in cands if isinstance(c, list)
                    and all(isinstance(r, dict) for r in c) and c), None)
    if not isinstance(sec, list):
        return []
    return [r for r in sec if isinstance(r, dict)]


def _cell(v) -> str:
    if isinstance(v, float):
        return html.escape(f"{v:.4g}")
    if isinstance(v, list | dict):
        return html.escape(json.dumps(v))
    return html.escape("" if v is None else str(v))


def _status_class(status) -> str:
    """CSS class of a claim status: reproduced, partly, differs, calibrated or other."""
    s = str(status or "").lower()
    if s.startswith("partly") or s.startswith("partial"):
        return "partly"
    if "not reproduced" in s or s.split()[:1] in (["differs"], ["fail"], ["mismatch"]):
        return "differs"
    if s in ("reproduced", "match", "pass", "matches"):
        return "reproduced"
    if s.startswith("calibrated"):
        return "calibrated"
    return "other"


def _git_describe() -> str:
    try:
        sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--", "ridelib",
                                "notebooks", "data"], capture_output=True, text=True,
                               timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return f"{sha}{' (uncommitted changes)' if dirty else ''}" if sha else ""


def index_page(pages, figures: dict, doc: dict, built: dict) -> str:
    """HTML of ``index.html``.

    ``pages``: list of (file, title, stem); ``figures``: figure name → notebook stem;
    ``doc``: the summary document; ``built``: stem → "executed" / "reused".
    """
    stems = {stem: (f, t) for f, t, stem in pages}
    nb_rows = "".join(
        f'<tr><td><a href="{f}">{html.escape(stem)}</a></td><td>{html.escape(t)}</td>'
        f"<td>{html.escape(built.get(stem, ''))}</td></tr>" for f, t, stem in pages)
    fig_rows = []
    for name, nb in sorted(figures.items(), key=lambda kv: (kv[1], kv[0])):
        page = stems.get(nb)
        nb_cell = (f'<a href="{page[0]}#rl-frames-{html.escape(name)}">{html.escape(nb)}</a>'
                   if page else f"{html.escape(nb)} <small>(no such notebook)</small>")
        fig_rows.append(
            f"<tr><td><code>{html.escape(name)}</code></td><td>{nb_cell}</td>"
            f'<td><a href="figures/{name}.png">PNG</a> · <a href="figures/{name}.pdf">PDF</a>'
            f'</td><td><img class="thumb" alt="{html.escape(name)}" '
            f'src="figures/{name}.png"></td></tr>')
    claims = _claims(doc)
    if claims:
        rows = "".join(
            f'<tr class="st-{_status_class(r.get("status"))}"><td>{_cell(r.get("id"))}</td>'
            f'<td>{_cell(r.get("paper"))}</td><td>{_cell(r.get("ours"))}</td>'
            f'<td>{_cell(r.get("status"))}</td><td>{_cell(r.get("note"))}</td></tr>'
            for r in claims)
        claims_html = ("<table><tr><th>claim</th><th>paper</th><th>ours</th><th>status</th>"
                       f"<th>note</th></tr>{rows}</table>")
    else:
        claims_html = ("<p><em>No <code>claims</code> section in summary.json yet.</em></p>")
    stamp = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    git = _git_describe()
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>ridelib report: {html.escape(PAPER_TITLE)}</title>
<style>
body {{ font: 15px/1.45 sans-serif; max-width: 62rem; margin: 2rem auto; padding: 0 1rem;
       color: #222; }}
table {{ border-collapse: collapse; margin: 0.5rem 0 1.5rem; }}
th, td {{ border-bottom: 1px solid #ddd; padding: 0.25rem 0.6rem; text-align: left;
          vertical-align: top; }}
th {{ background: #f4f4f4; }}
img.thumb {{ height: 60px; }}
tr.st-reproduced td:nth-child(4) {{ color: #1a7f37; font-weight: bold; }}
tr.st-partly td:nth-child(4) {{ color: #9a6700; font-weight: bold; }}
tr.st-differs td:nth-child(4) {{ color: #b42318; font-weight: bold; }}
tr.st-calibrated td:nth-child(4) {{ color: #0550ae; }}
.meta {{ color: #666; font-size: 13px; }}
</style></head>
<body>
<h1>{html.escape(PAPER_TITLE)}</h1>
<p>A reproduction workbook (<code>ridelib</code>). Each page below is an executed notebook,
exported for offline reading: code is folded, figures are inline, and the interactive sliders
are replaced by frames precomputed when the report was built.</p>
<p class="meta">Built {stamp}{f" from commit {html.escape(git)}" if git else ""}.
Numbers: <a href="summary.json">summary.json</a>.</p>
<h2>Notebooks</h2>
<table><tr><th>notebook</th><th>title</th><th>this build</th></tr>{nb_rows}</table>
<h2>Reproduction of the paper's claims</h2>
{claims_html}
<h2>Figures and notebooks</h2>
<table><tr><th>figure</th><th>notebook</th><th>files (default slider values)</th><th></th></tr>
{"".join(fig_rows)}</table>
</body></html>
"""


# --------------------------------------------------------------------------- build


def _folder_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def _read_state(out: Path) -> dict:
    try:
        state = json.loads((out / ".build.json").read_text())
    except (OSError, ValueError):
        return {}
    return state if state.get("schema") == BUILD_SCHEMA else {}


class _Runner:
    """Executes notebooks one after another in a worker thread.

    The kernels are separate processes, so while one runs the main thread draws slider frames
    on the other core. :meth:`abort` stops a failed build quickly: it kills the running kernel
    (one this runner started) and cancels the notebooks still queued.
    """

    def __init__(self):
        from concurrent.futures import ThreadPoolExecutor

        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ridelib-notebook")
        self._km = None
        self._stop = False

    def submit(self, label: str, path: Path):
        return self._pool.submit(self._run, label, path)

    def _run(self, label, path):
        if self._stop:
            raise NotebookError(f"{path.name}: not run (build stopped)")
        print(f"{label} {path.name}: executing ...", flush=True)
        t0 = time.perf_counter()
        nb = execute(path, started=self._started)
        return nb, time.perf_counter() - t0

    def _started(self, km):
        self._km = km
        if self._stop:
            raise NotebookError("build stopped")

    def abort(self):
        self._stop = True
        proc = getattr(getattr(self._km, "provisioner", None), "process", None)
        if proc is not None and proc.poll() is None:
            proc.kill()
        self._pool.shutdown(wait=True, cancel_futures=True)

    def close(self):
        self._pool.shutdown(wait=True)


def _slowest_cell(nb) -> tuple[int, float] | None:
    """(index, seconds) of the slowest cell, from nbclient's timing metadata."""
    best = None
    for i, cell in enumerate(nb.cells):
        t = cell.get("metadata", {}).get("execution", {})
        try:
            a = _dt.datetime.fromisoformat(t["iopub.execute_input"].replace("Z", "+00:00"))
            b = _dt.datetime.fromisoformat(t["shell.execute_reply"].replace("Z", "+00:00"))
        except (KeyError, ValueError, AttributeError):
            continue
        if best is None or (b - a).total_seconds() > best[1]:
            best = (i, (b - a).total_seconds())
    return best


def _prepare_kernel_side() -> None:
    """Import, in the main thread, what the notebook worker thread would import lazily.

    A module that the worker is half-way through importing is already in ``sys.modules``;
    matplotlib peeks there for IPython and then calls ``IPython.get_ipython`` on a partially
    initialised module (seen: "partially initialized module 'IPython' has no attribute
    'get_ipython'"). Looking the kernel up here imports jupyter_client's lazy parts (which import
    IPython) and fails early, with a clear message, if the kernel is not installed.
    """
    import IPython  # noqa: F401  (ipykernel's dependency: always there with the kernel)
    import jupyter_client.provisioning  # noqa: F401
    import nbclient  # noqa: F401
    import nbclient.exceptions  # noqa: F401
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        import psutil  # noqa: F401  (jupyter_client imports it when it stops a kernel)
    except ImportError:
        pass

    try:
        KernelSpecManager().get_kernel_spec(KERNEL_NAME)
    except NoSuchKernel as exc:
        raise ValueError(f"no Jupyter kernel named {KERNEL_NAME!r}: install it with "
                         "`python -m ipykernel install --sys-prefix --name python3` "
                         "(`make` does this)") from exc


def _raise_first_failure(futures) -> None:
    for fut in futures:
        if fut.done() and not fut.cancelled() and fut.exception() is not None:
            raise fut.exception()


def _figures_needed(path: Path, stem: str, registry: dict) -> list[str]:
    """Slider figures a notebook's page shows: the ones its cells ``show`` and its own."""
    import nbformat

    nb = nbformat.read(path, as_version=4)
    shown = [n for c in nb.cells if c.cell_type == "code" for n in _shown_figures(c.source)]
    mine = [n for n, spec in registry.items() if spec.notebook == stem]
    return list(dict.fromkeys(n for n in shown + mine if n in registry))


def build(out="reports", force: bool = False, *, notebooks_dir=None, sections=None,
          figures=None) -> Path:
    """Build the offline report into ``out`` (see the module docstring); return ``out``.

    Parameters
    ----------
    out : path
        Report folder. It is replaced only after a complete, successful build.
    force : bool
        Execute every notebook even if its inputs are unchanged since the last build.
    notebooks_dir : path, optional
        Folder of the notebooks (default ``notebooks/`` of the repository).
    sections : list of str, optional
        Summary sections to compute (default all; ``[]`` for none).
    figures : list of str, optional
        Slider figures written to ``figures/`` (default every registered one).

    Raises
    ------
    NotebookError
        A notebook (named, with the cell index) or a slider figure failed; ``out`` is untouched.
    """
    from . import summary, widgets

    t_all = time.perf_counter()
    out = Path(out)
    nb_paths = notebooks(notebooks_dir)
    registry = widgets.registry()
    fig_names = sorted(registry) if figures is None else list(figures)
    for name in fig_names:
        widgets.get(name)  # ValueError naming the known figures
    if out.exists() and not out.is_dir():
        raise ValueError(f"out={str(out)!r} exists and is not a folder")
    out.parent.mkdir(parents=True, exist_ok=True)
    old_state = {} if force else _read_state(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.build-", dir=out.parent))
    tmp.chmod(0o755)  # mkdtemp's 0700 would make the published folder private
    try:
        print(f"== summary -> {out / 'summary.json'}", flush=True)
        doc = summary.write(tmp / "summary.json", sections, verbose=True)
        (tmp / "summary.json").chmod(0o644)

        digest = _code_and_data_digest()
        state = {"schema": BUILD_SCHEMA, "notebooks": {},
                 "figures": {"digest": digest, "names": fig_names}}
        # the figure files depend on ridelib and data only: reuse them when those are unchanged
        old_figs = old_state.get("figures", {})
        reuse_figs = (old_figs.get("digest") == digest and old_figs.get("names") == fig_names
                      and all((out / "figures" / f"{f}.{ext}").is_file()
                              for f in fig_names for ext in ("png", "pdf")))
        built, frames_cache = {}, {}
        n = len(nb_paths)
        print(f"== {n} notebook(s) from {nb_paths[0].parent if nb_paths else '-'}", flush=True)
        plan = []
        for i, path in enumerate(nb_paths, 1):
            item = {"label": f"[{i}/{n}]", "path": path, "stem": path.stem,
                    "page": f"{path.stem}.html", "hash": input_hash(path, digest)}
            prev = old_state.get("notebooks", {}).get(path.stem, {})
            item["reuse"] = prev if (prev.get("hash") == item["hash"]
                                     and (out / item["page"]).is_file()) else None
            plan.append(item)
        (tmp / "figures").mkdir()
        _prepare_kernel_side()
        runner = _Runner()
        try:
            futures = {it["stem"]: runner.submit(it["label"], it["path"])
                       for it in plan if it["reuse"] is None}
            needed = {it["stem"]: _figures_needed(it["path"], it["stem"], registry)
                      for it in plan if it["reuse"] is None}
            # drawing work for the main thread while the kernels run, in the order needed
            jobs = [("frames", f) for fs in needed.values() for f in fs]
            if reuse_figs:
                for f in fig_names:
                    for ext in ("png", "pdf"):
                        shutil.copy2(out / "figures" / f"{f}.{ext}", tmp / "figures")
            else:
                jobs += [("file", f) for f in fig_names]
            t_files = 0.0

            def do_job():
                nonlocal t_files
                kind, name = jobs.pop(0)
                if kind == "frames":
                    _frames(frames_cache, name)
                else:
                    t0 = time.perf_counter()
                    write_figure_files([name], tmp / "figures")
                    t_files += time.perf_counter() - t0

            pages = []
            for it in plan:
                stem, page_name = it["stem"], it["page"]
                if it["reuse"] is not None:
                    shutil.copy2(out / page_name, tmp / page_name)
                    state["notebooks"][stem] = it["reuse"]
                    built[stem] = "reused (unchanged)"
                    pages.append((page_name, it["reuse"].get("title", stem), stem))
                    print(f"{it['label']} {it['path'].name}: unchanged, skipped "
                          f"(reusing {page_name})", flush=True)
                    continue
                fut = futures[stem]
                while jobs and (not fut.done() or any(f not in frames_cache
                                                      for f in needed[stem])):
                    _raise_first_failure(futures.values())
                    do_job()
                nb, t_exec = fut.result()
                t0 = time.perf_counter()
                mine = [f for f, spec in registry.items() if spec.notebook == stem]
                page = export_page(nb, stem, frames=frames_cache, registered=mine)
                (tmp / page_name).write_text(page, encoding="utf-8")
                title = _title(nb, stem)
                state["notebooks"][stem] = {"hash": it["hash"], "title": title,
                                            "execute_s": round(t_exec, 2)}
                built[stem] = f"executed in {t_exec:.1f} s"
                pages.append((page_name, title, stem))
                slow = _slowest_cell(nb)
                slow = f" (slowest: cell {slow[0]}, {slow[1]:.1f} s)" if slow else ""
                print(f"      {it['path'].name}: executed in {t_exec:.1f} s{slow}; page "
                      f"{(tmp / page_name).stat().st_size / 1e6:.2f} MB, exported in "
                      f"{time.perf_counter() - t0:.1f} s", flush=True)
            while jobs:
                do_job()
        except BaseException:
            runner.abort()
            raise
        finally:
            runner.close()
        print(f"== {len(fig_names)} figure file(s) in {out / 'figures'} "
              + ("(unchanged, reused)" if reuse_figs else f"({t_files:.1f} s)"), flush=True)

        titles = [(f, t) for f, t, _ in pages]
        for j, (page_name, _t, _s) in enumerate(pages):
            p = tmp / page_name
            p.write_text(_with_nav(p.read_text(encoding="utf-8"), titles, j), encoding="utf-8")
        fig_map = {n: registry[n].notebook for n in fig_names}
        (tmp / "index.html").write_text(index_page(pages, fig_map, doc, built), encoding="utf-8")
        (tmp / ".build.json").write_text(json.dumps(state, indent=2) + "\n")
        for page in tmp.glob("*.html"):
            bad = external_references(page.read_text(encoding="utf-8"))
            if bad:
                raise NotebookError(f"{page.name} would load from a network: {bad[:3]}")
        _carry_over(out, tmp)
        size = _folder_bytes(tmp)
        _swap(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    warn = "  WARNING: above the 20 MB budget" if size > SIZE_WARN_BYTES else ""
    print(f"== report {out}/index.html: {size / 1e6:.1f} MB{warn}; "
          f"total {time.perf_counter() - t_all:.1f} s", flush=True)
    return out


def _carry_over(out: Path, tmp: Path) -> None:
    """Copy entries of the old report folder the build does not own (e.g. benchmark output)."""
    if not out.is_dir():
        return
    for p in out.iterdir():
        if _OWNED.match(p.name) or (tmp / p.name).exists():
            continue
        if p.is_dir():
            shutil.copytree(p, tmp / p.name, symlinks=True)
        else:
            shutil.copy2(p, tmp / p.name)
        print(f"      kept {p} (not produced by the report)", flush=True)


def _swap(tmp: Path, out: Path) -> None:
    """Put the finished build in place of ``out``; restore ``out`` if the rename fails."""
    if not out.exists():
        tmp.rename(out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    old.rmdir()
    out.rename(old)
    try:
        tmp.rename(out)
    except BaseException:
        old.rename(out)
        raise
    shutil.rmtree(old, ignore_errors=True)
