"""The site's equations are mathematics, not code literals (issue 20, "Learning").

Each page's labelled equations must sit in display maths (MyST dollarmath: a ``$$ ... $$``
block carrying ``\\tag{NAME}``, or followed by ``(NAME)``), the API docstrings that carry
the key equations must state them in ``.. math::`` blocks, and the site must load MathJax
from its own ``_static`` copy (sphinx-mathjax-offline), so that a page cannot go back to
literal equations, or the maths to a CDN, unnoticed.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"

#: Page -> the equation names it states in display maths.
PAGE_EQUATIONS: dict[str, tuple[str, ...]] = {
    "method.md": ("N1",),
    "damage.md": tuple(f"D{k}" for k in range(1, 14)),
    "fleets.md": ("F1", "F2", "F3", "W1", "W2", "W4"),
    "pavement-life.md": ("T1", "T2", "T3", "T4", "T5", "L1", "L2"),
    "suspensions.md": ("S1", "L1", "L2", "L3"),
    "vehicles.md": tuple(f"V{k}" for k in range(1, 10)),
    "seed-equations.md": ("Eq 6, 7", "Eq 8a", "Eq 8b", "Eq 8c", "Eq 8d", "Eq 8e", "Eq 8f",
                          "Eq 8g", "Eq 10", "Eq 11", "Eq 12", "Eq 13", "Eq 16"),
    # no named equations: display maths all the same
    "pavement-response.md": (),
    "roughness.md": (),
}

#: Module -> the equation names its docstring states in ``.. math::`` blocks.
DOCSTRING_EQUATIONS: dict[str, tuple[str, ...]] = {
    "pitchroll.pavement.transfer": ("T1", "T2", "T3", "T4", "T5"),
    "pitchroll.pavement.wim": ("W4",),
    "pitchroll.solvers.linearised": ("S1", "L1", "L2", "L3"),
    "pitchroll.vehicles.suspension": ("S1",),
}

_DISPLAY = re.compile(r"^\$\$\n(.*?)\n\$\$[ \t]*(\([^)\n]*\))?[ \t]*$", re.S | re.M)
_TAG = re.compile(r"\\tag\{([^}]*)\}")


def display_blocks(text: str) -> list[tuple[str, str | None]]:
    """The ``$$ ... $$`` blocks of a MyST page: (body, the label after the block or None)."""
    return [(m.group(1), m.group(2)) for m in _DISPLAY.finditer(text)]


def block_names(blocks: list[tuple[str, str | None]]) -> set[str]:
    """Equation names the blocks carry: their ``\\tag{...}`` or the ``(NAME)`` after them."""
    names: set[str] = set()
    for body, label in blocks:
        names.update(_TAG.findall(body))
        if label:
            names.add(label.strip("()"))
    return names


def math_directives(doc: str) -> list[str]:
    """Bodies of the ``.. math::`` directives of a docstring (the indented lines after)."""
    bodies, lines = [], doc.splitlines()
    for i, line in enumerate(lines):
        if line.strip() == ".. math::":
            indent = len(line) - len(line.lstrip())
            body = []
            for nxt in lines[i + 1:]:
                if nxt.strip() and len(nxt) - len(nxt.lstrip()) <= indent:
                    break
                body.append(nxt)
            bodies.append("\n".join(body).strip())
    return bodies


def well_formed(body: str) -> str | None:
    """Why a display equation cannot render (None when it can): unbalanced braces or
    environments, or ``\\\\`` beside ``\\tag`` (Sphinx wraps a ``\\\\`` in ``split``, where
    MathJax refuses ``\\tag``: rows are separated by ``\\cr`` inside ``aligned``)."""
    depth = 0
    for ch in re.sub(r"\\[{}]", "", body):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return "a '}' closes nothing"
    if depth:
        return "unbalanced braces"
    if re.findall(r"\\begin\{(\w+\*?)\}", body) != re.findall(r"\\end\{(\w+\*?)\}", body)[::-1]:
        return "\\begin and \\end do not match"
    if "\\tag" in body and "\\\\" in body:
        return "\\\\ beside \\tag (use \\cr inside aligned)"
    if "\n\n" in body:
        return "a blank line splits the equation"
    return None


@pytest.mark.parametrize("page", sorted(PAGE_EQUATIONS))
def test_page_states_its_equations_in_display_maths(page: str) -> None:
    text = (DOCS / page).read_text(encoding="utf-8")
    blocks = display_blocks(text)
    assert blocks, f"{page}: no display maths ($$ ... $$)"
    missing = [n for n in PAGE_EQUATIONS[page] if n not in block_names(blocks)]
    assert not missing, f"{page}: equations not in display maths: {missing}"
    for body, _ in blocks:
        assert well_formed(body) is None, f"{page}: {well_formed(body)}: {body[:60]!r}"
    # the old form, an indented literal line ending in the name, is gone
    for name in PAGE_EQUATIONS[page]:
        old = re.compile(r"^ {4}\S.*\(" + re.escape(name) + r"\)\s*$", re.M)
        assert not old.search(text), f"{page}: ({name}) is still a literal block"


@pytest.mark.parametrize("module", sorted(DOCSTRING_EQUATIONS))
def test_docstring_states_its_equations_in_math_directives(module: str) -> None:
    doc = importlib.import_module(module).__doc__ or ""
    bodies = math_directives(doc)
    tags = {t for body in bodies for t in _TAG.findall(body)}
    missing = [n for n in DOCSTRING_EQUATIONS[module] if n not in tags]
    assert not missing, f"{module}: equations not in .. math:: blocks: {missing}"
    for body in bodies:
        assert well_formed(body) is None, f"{module}: {well_formed(body)}: {body[:60]!r}"


def test_the_checks_see_a_literal_equation_and_a_broken_one() -> None:
    """The finders reject what the pages used to hold, and malformed maths."""
    literal = "text\n\n    P_w(x) = P_s,w + F_w(x + a_w)          (F1)\n\nmore\n"
    assert "F1" not in block_names(display_blocks(literal))
    tagged = "$$\nP_w(x) = P_{s,w} + F_w(x + a_w) \\tag{F1}\n$$\n"
    labelled = "$$\nP_w(x) = P_{s,w}\n$$ (F1)\n"
    assert block_names(display_blocks(tagged)) == {"F1"}
    assert block_names(display_blocks(labelled)) == {"F1"}
    assert well_formed("\\frac{a}{b} \\tag{X}") is None
    assert well_formed("\\frac{a}{b \\tag{X}") is not None
    assert well_formed("a \\\\ b \\tag{X}") is not None
    assert well_formed("\\begin{aligned} a \\cr b \\end{split}") is not None
    doc = "Text.\n\n.. math::\n\n    a = b \\tag{T9}\n\nAfter.\n"
    assert math_directives(doc) == ["a = b \\tag{T9}"]


def _conf_assignments() -> dict[str, ast.expr]:
    tree = ast.parse((DOCS / "conf.py").read_text(encoding="utf-8"))
    return {t.id: node.value for node in tree.body if isinstance(node, ast.Assign)
            for t in node.targets if isinstance(t, ast.Name)}


def test_conf_loads_mathjax_offline() -> None:
    conf = _conf_assignments()
    extensions = ast.literal_eval(conf["extensions"])
    assert "sphinx.ext.mathjax" in extensions
    assert "sphinx-mathjax-offline" in extensions
    assert "dollarmath" in ast.literal_eval(conf["myst_enable_extensions"])
    # no CDN: mathjax_path is left to the offline extension (its _static/mathjax copy)
    if "mathjax_path" in conf:
        assert "://" not in ast.literal_eval(conf["mathjax_path"])
