#!/usr/bin/python3
"""compare_reports.py A.json ID_A B.json ID_B: are two `uavrecon sweep report --json` outputs of
the same sweep, run under two sweep ids, equal in every per-point figure?

Sweep ids and mission ids are neutralised (ID_A-007 and ID_B-007 are the same mission), and
wall-clock figures (wall time, real-time factor, peak memory, report times) are left out: they
differ between any two runs. Numbers must agree to 1e-9 relative (means of the same values in
another order may differ in the last bit). Prints every difference; exit 0 equal, 1 not.
"""
import json
import math
import re
import sys

WALL_CLOCK = re.compile(r"wall|real_time_factor|resident|generated|created|elapsed|duration|host",
                        re.IGNORECASE)


def neutral(value, sweep_id):
    if isinstance(value, dict):
        return {neutral(k, sweep_id): neutral(v, sweep_id) for k, v in value.items()
                if not WALL_CLOCK.search(k)}
    if isinstance(value, list):
        return [neutral(v, sweep_id) for v in value]
    if isinstance(value, str):
        return re.sub(rf"(?<![a-z0-9-]){re.escape(sweep_id)}(?![a-z0-9])", "<SWEEP>", value)
    return value


def differences(a, b, path="$"):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                yield f"{path}.{k}: only in {'B' if k not in a else 'A'}"
            else:
                yield from differences(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} items vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{path}[{i}]")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        if not (a == b or (math.isnan(a) and math.isnan(b)) or
                math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)):
            yield f"{path}: {a!r} vs {b!r}"
    elif a != b:
        yield f"{path}: {a!r} vs {b!r}"


def count_numbers(value):
    if isinstance(value, dict):
        return sum(count_numbers(v) for v in value.values())
    if isinstance(value, list):
        return sum(count_numbers(v) for v in value)
    return int(isinstance(value, (int, float)) and not isinstance(value, bool))


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        a = neutral(json.load(f), argv[2])
    with open(argv[3]) as f:
        b = neutral(json.load(f), argv[4])
    diffs = list(differences(a, b))
    for d in diffs:
        print(f"compare_reports: {d}", file=sys.stderr)
    figures = count_numbers(a)
    if figures == 0:
        print("compare_reports: the reports hold no figures", file=sys.stderr)
        return 1
    if diffs:
        print(f"compare_reports: {len(diffs)} differences", file=sys.stderr)
        return 1
    print(f"compare_reports: equal ({figures} figures compared)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
