"""The CPU seconds of each phase of a ``tetraj`` command, this process's and its forked children's
(the figures' drawing child), beside the command's own wall-time line ``Time by phase``.

On a loaded machine wall times say little; a phase's CPU seconds are about its wall time on an idle
one (the larger of the two shares when a child draws at the same time).

    python bench/cli_phases.py plan examples/paper.toml --runs 3 --out /tmp/paper
"""

from __future__ import annotations

import os
import sys

from tetraj import cli, outputs


def main(argv: list[str]) -> int:
    cpu: dict[str, tuple[float, float]] = {}
    last = [os.times()]
    lap = outputs.Phases.lap

    def timed_lap(self: outputs.Phases, name: str) -> None:
        lap(self, name)
        now, before = os.times(), last[0]
        own = now.user - before.user + now.system - before.system
        kids = now.children_user - before.children_user + now.children_system - before.children_system
        o, k = cpu.get(name, (0.0, 0.0))
        cpu[name] = (o + own, k + kids)
        last[0] = now

    outputs.Phases.lap = timed_lap
    code = cli.main(argv)
    parts = ", ".join(f"{name} {own:.3f} + {kids:.3f} s" for name, (own, kids) in cpu.items())
    print(f"CPU by phase (this process + children): {parts}", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
