"""The command line's plain line printer (:mod:`beadpath.cli.consoles`) writes what rich
writes, for every line it takes on (and leaves the others to rich)."""

from __future__ import annotations

import io
import random

import pytest
from beadpath.cli.consoles import WIDTH, _plain, wrap
from rich.console import Console


def _rich(text: str, width: int) -> str:
    out = io.StringIO()
    Console(file=out, width=width, emoji=False).print(text, highlight=False)
    return out.getvalue()


def _texts(seed: int, n: int, width: int) -> list[str]:
    rng = random.Random(seed)
    sizes = [1, 2, 5, max(1, width // 3), max(1, width - 1), width]
    letters = "abcdefghijklmnopqrstuvwxyz0123456789.,;:()%=/-+_'\"!?<>{}#*&]"
    out = []
    for _ in range(n):
        words = [
            "".join(rng.choice(letters) for _ in range(rng.choice(sizes))) for _ in range(rng.randint(0, 40))
        ]
        out.append(" ".join(words))
    return out


@pytest.mark.parametrize("width", [8, 17, 40, WIDTH])
def test_wrap_is_riches_word_wrap(width):
    texts = _texts(width, 600, width)
    texts += [
        "",
        "a" * width,
        "a" * (width - 1) + " b",
        "a" * width + " b",
        ("x" * (width // 2 - 1) + " ") * 5,
    ]
    taken = 0
    for text in texts:
        if not _plain(text, width):
            continue
        taken += 1
        assert "".join(line + "\n" for line in wrap(text, width)) == _rich(text, width), text
    assert taken > 100


def test_lines_rich_must_print_are_left_to_it():
    width = 20
    for text in ["wrote [x].gcode", "a  b", " a", "a ", "tab\there", "é", "x" * 21, "a\nb"]:
        assert not _plain(text, width), text
