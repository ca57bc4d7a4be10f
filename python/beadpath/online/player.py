"""A self-contained HTML player of an animation's frames (``animation.html`` of
``beadpath simulate``).

The frames are PNG images embedded as ``data:`` URIs and the player is a few lines of
inline script: play and pause, a frame at a time, a slider, the speed, each marked moment
(a re-plan) a button that jumps to it, and the keys (space, arrows, Home, End). Nothing
is fetched: the page's content security policy allows no source but itself and ``data:``
images, so it plays the same from a file, offline, as an e-mail attachment.

matplotlib's ``to_jshtml`` was not taken: its page loads Font Awesome from a CDN (a
network reference), it draws every frame again (without the animation's blitting) and
embeds full-colour PNGs; this player embeds the frames already drawn for the GIF, in
its palette (a third of the size: 0.31 MB against 0.90 MB for 12 frames of the example).
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Sequence
from pathlib import Path

__all__ = ["player_html", "write_player"]

_CSP = "default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'"

_STYLE = """
body { font: 14px system-ui, sans-serif; margin: 1em; color: #222; }
h1 { font-size: 1.1em; margin: 0 0 .5em; }
#frame { display: block; border: 1px solid #ccc; max-width: 100%; image-rendering: auto; }
.bar { display: flex; gap: .4em; align-items: center; margin: .5em 0; flex-wrap: wrap; }
.bar button { font-size: 1em; min-width: 2.4em; }
#slider { flex: 1; min-width: 12em; }
#caption { font-family: ui-monospace, monospace; min-height: 1.4em; }
#marks button { margin: 0 .3em .3em 0; }
"""

_SCRIPT = """
const img = document.getElementById("frame"), slider = document.getElementById("slider");
const label = document.getElementById("label"), caption = document.getElementById("caption");
const play = document.getElementById("play"), speed = document.getElementById("speed");
let k = 0, timer = null;
function show(i) {
  k = Math.max(0, Math.min(FRAMES.length - 1, i));
  img.src = FRAMES[k]; slider.value = k; caption.textContent = CAPTIONS[k];
  label.textContent = (k + 1) + " / " + FRAMES.length;
}
function tick() {
  if (k >= FRAMES.length - 1) { stop(); return; }
  show(k + 1); timer = setTimeout(tick, DURATIONS[k] / Number(speed.value));
}
function start() {
  if (k >= FRAMES.length - 1) show(0);
  play.textContent = "\\u275a\\u275a"; timer = setTimeout(tick, DURATIONS[k] / Number(speed.value));
}
function stop() { clearTimeout(timer); timer = null; play.textContent = "\\u25b6"; }
play.onclick = () => (timer ? stop() : start());
document.getElementById("first").onclick = () => { stop(); show(0); };
document.getElementById("prev").onclick = () => { stop(); show(k - 1); };
document.getElementById("next").onclick = () => { stop(); show(k + 1); };
document.getElementById("last").onclick = () => { stop(); show(FRAMES.length - 1); };
slider.oninput = () => { stop(); show(Number(slider.value)); };
const marks = document.getElementById("marks");
for (const [i, text] of MARKS) {
  const b = document.createElement("button"); b.textContent = text;
  b.onclick = () => { stop(); show(i); }; marks.appendChild(b);
}
document.addEventListener("keydown", (e) => {
  if (e.key === " ") { e.preventDefault(); timer ? stop() : start(); }
  else if (e.key === "ArrowRight") { stop(); show(k + 1); }
  else if (e.key === "ArrowLeft") { stop(); show(k - 1); }
  else if (e.key === "Home") { stop(); show(0); }
  else if (e.key === "End") { stop(); show(FRAMES.length - 1); }
});
slider.max = FRAMES.length - 1; show(0);
"""


def player_html(
    pngs: Sequence[bytes],
    durations: Sequence[int],
    captions: Sequence[str],
    title: str,
    marks: Sequence[tuple[int, str]] = (),
    size: tuple[int, int] | None = None,
) -> str:
    """The player's page: ``pngs`` (PNG files' bytes) shown ``durations`` ms each with
    their ``captions``, ``marks`` the ``(frame, label)`` buttons, ``size`` the frames'
    (width, height) pixels."""
    if not (len(pngs) == len(durations) == len(captions)) or not pngs:
        raise ValueError("player_html: as many durations and captions as frames, at least one")
    frames = ["data:image/png;base64," + base64.b64encode(p).decode("ascii") for p in pngs]
    dims = f' width="{size[0]}" height="{size[1]}"' if size else ""

    def js(name: str, value: object) -> str:
        return f"const {name} = " + json.dumps(value).replace("</", "<\\/") + ";\n"

    data = (
        js("FRAMES", frames)
        + js("DURATIONS", [int(d) for d in durations])
        + js("CAPTIONS", list(captions))
        + js("MARKS", [[int(i), str(t)] for i, t in marks])
    )
    t = html.escape(title)
    return (
        '<!doctype html>\n<html lang="en"><head><meta charset="utf-8">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{_CSP}">\n'
        f"<title>{t}</title>\n<style>{_STYLE}</style></head>\n<body>\n<h1>{t}</h1>\n"
        f'<img id="frame" alt="frame"{dims}>\n'
        '<div class="bar"><button id="first" title="first (Home)">&#x23ee;</button>'
        '<button id="prev" title="previous (left)">&#x276e;</button>'
        '<button id="play" title="play / pause (space)">&#x25b6;</button>'
        '<button id="next" title="next (right)">&#x276f;</button>'
        '<button id="last" title="last (End)">&#x23ed;</button>'
        '<input id="slider" type="range" min="0" value="0" step="1">'
        '<span id="label"></span>'
        '<select id="speed" title="speed"><option value="0.5">0.5x</option>'
        '<option value="1" selected>1x</option><option value="2">2x</option>'
        '<option value="4">4x</option></select></div>\n'
        '<div id="caption"></div>\n<div id="marks"></div>\n'
        f"<script>\n{data}{_SCRIPT}</script>\n</body></html>\n"
    )


def write_player(
    path: str | Path,
    pngs: Sequence[bytes],
    durations: Sequence[int],
    captions: Sequence[str],
    title: str,
    marks: Sequence[tuple[int, str]] = (),
    size: tuple[int, int] | None = None,
) -> Path:
    """Write :func:`player_html` to ``path``; the path."""
    p = Path(path)
    p.write_text(player_html(pngs, durations, captions, title, marks, size), encoding="utf-8")
    return p
