"""The sonar's noise is drawn per batch of pings (``sonar.cast_pings``: each kind of draw for
all the pings of a cast at once; a procedure casts its pings in a few batches), where it
was once drawn ping by ping. The readings must come from the same distribution: for every
feature of every case, today's readings against those recorded from the per-ping stream
(tests/data/noise_reference.json, ``tools/record_noise_reference.py`` run on a checkout
that drew per ping) -- a two-sample Kolmogorov-Smirnov test on numeric features, Fisher's
exact test on booleans, and the same Table 4 error bounds (95 % of readings within the
procedure's expected error of the noise-free value)."""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from hero_sim.senses.procedures import PROCEDURES, parse_feature
from tests.hero_sim.senses.noise_readings import CASES, readings

pytestmark = pytest.mark.physics  # MuJoCo simulations

REFERENCE = json.loads(
    (Path(__file__).resolve().parents[2] / "data" / "noise_reference.json").read_text()
)
#: Per-feature significance: with about 20 features tested, a sound stream fails one by
#: chance once in 50 runs at most (Bonferroni).
ALPHA = 0.001


@pytest.fixture(scope="module")
def today():
    # Other seeds than the reference's: the two samples are independent draws.
    return readings(CASES, REFERENCE["readings"], first_seed=10_000)


def test_every_feature_reads_from_the_same_distribution(today):
    assert set(today) == set(REFERENCE["cases"])
    checked = set()
    for case, feats in REFERENCE["cases"].items():
        for name, ref in feats.items():
            now = today[case][name]
            assert now["clean"] == ref["clean"], (case, name)  # noise-free: the same bits
            old, new = ref["noisy"], now["noisy"]
            assert None not in old + new, (case, name)
            if isinstance(ref["clean"], bool):
                table = [[sum(old), len(old) - sum(old)], [sum(new), len(new) - sum(new)]]
                p = stats.fisher_exact(table).pvalue
            else:
                p = stats.ks_2samp(old, new).pvalue
            assert p > ALPHA, (case, name, p)
            checked.add(name.split("@")[0])
    # Every feature of Table 4 is among them.
    assert checked == {f for p in PROCEDURES.values() for f in p.features}


def _within(values, clean: float, error: float) -> list[int]:
    """How many of ``values`` lie within ``error`` of ``clean``, and how many do not."""
    inside = sum(abs(v - clean) <= error + 1e-9 for v in values)
    return [inside, len(values) - inside]


def test_the_table_4_error_bounds_hold_as_before(today):
    """As often within the procedure's expected error of the noise-free value as before,
    feature by feature and over each kind of procedure (Fisher's exact test; the 95 %
    bounds themselves: test_procedures.py's test_noisy_measurements_stay_within_...)."""
    kinds: dict[str, list] = {}
    for case, feats in REFERENCE["cases"].items():
        for name, ref in feats.items():
            if isinstance(ref["clean"], bool):
                continue
            _, proc, _, _ = parse_feature(name)
            err = PROCEDURES[proc.name].error
            old = _within(ref["noisy"], ref["clean"], err)
            new = _within(today[case][name]["noisy"], ref["clean"], err)
            assert stats.fisher_exact([old, new]).pvalue > ALPHA, (case, name, old, new)
            kind = "scan" if "Scan" in proc.name else proc.name[-1] + " deg"
            kinds.setdefault(kind, []).append((old, new))
    assert set(kinds) == {"1 deg", "5 deg", "scan"}
    for kind, pairs in kinds.items():
        old = np.sum([o for o, _ in pairs], axis=0).tolist()
        new = np.sum([n for _, n in pairs], axis=0).tolist()
        assert stats.fisher_exact([old, new]).pvalue > ALPHA, (kind, old, new)
        assert new[0] / sum(new) >= 0.9, (kind, new)
