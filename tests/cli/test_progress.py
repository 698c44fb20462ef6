"""soccerlog/cli/progress.py: a bar on a terminal, a line per step of a phase elsewhere, nothing with --quiet.
(The long commands' own reports off a terminal are checked by tests/cli/test_readme.py.)"""

from __future__ import annotations

import io

from soccerlog.cli.progress import Phases, Progress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_off_a_terminal_a_line_per_tenth_of_the_phase() -> None:
    out = io.StringIO()
    with Progress("train", "training v null", total=1000, unit="tick", file=out) as p:
        for done in range(0, 1001, 7):  # as on_tick reports a game's ticks
            p.set(done)
        p.set(1000)
    lines = out.getvalue().splitlines()
    assert lines[0] == "soccerlog train: training v null: 0/1000 ticks"
    assert lines[-1] == "soccerlog train: training v null: 1000/1000 ticks"
    assert 10 <= len(lines) <= 12
    assert "\r" not in out.getvalue()


def test_a_short_phase_gets_a_line_per_item_and_its_end_once() -> None:
    out = io.StringIO()
    p = Progress("evaluate", "evaluating random", total=3, unit="game", file=out, initial=1)
    p.update()
    p.update()
    p.close()
    p.close()
    assert out.getvalue().splitlines() == [
        "soccerlog evaluate: evaluating random: 1/3 games",
        "soccerlog evaluate: evaluating random: 2/3 games",
        "soccerlog evaluate: evaluating random: 3/3 games",
    ]


def test_an_interrupted_phase_says_where_it_stopped() -> None:
    out = io.StringIO()
    with Progress("tournament", "tournament", total=100, unit="game", file=out) as p:
        p.update(5)
    assert out.getvalue().splitlines()[-1] == "soccerlog tournament: tournament: 5/100 games"


def test_a_terminal_gets_a_bar_and_quiet_gets_nothing() -> None:
    tty = Terminal()
    with Progress("record", "brian v null", total=10, unit="tick", file=tty) as p:
        p.update(10)
    assert "\r" in tty.getvalue() and "0/10 [" in tty.getvalue()  # a tqdm bar, redrawn in place
    quiet = io.StringIO()
    with Progress("record", "brian v null", total=10, unit="tick", file=quiet, quiet=True) as p:
        p.update(10)
    assert quiet.getvalue() == ""


def test_phases_close_the_previous_one() -> None:
    phases = Phases("evolve", "individual", quiet=True)
    phases.start("generation 0 (0..1)", 2)
    first = phases.current
    phases.start("generation 1 (0..1)", 2)
    assert first is not None and first._closed and phases.current is not first
