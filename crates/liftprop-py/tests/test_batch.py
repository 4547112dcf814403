"""evaluate_batch: equal to single calls bit for bit, failures as rows,
independent of threads; the interpreter is released and objects are safe
to share between threads."""

import threading
import time

import numpy as np
import pytest

import liftprop

SPEEDS = [8.0, 14.0, 20.0, 26.0]


def test_batch_equals_single_calls_bit_for_bit(example):
    ov = [{"operating.v_inf": v, "operating.alpha_h_deg": a} for v in SPEEDS for a in (0.0, 10.0)]
    b = liftprop.evaluate_batch(example, ov, chain=1)
    assert list(b["index"]) == list(range(len(ov)))
    assert b["index"].dtype == np.int64
    assert all(s == "ok" for s in b["status"])
    for i, o in enumerate(ov):
        c = example.with_overrides(o)
        h = liftprop.harmonic(c).to_dict()
        s = liftprop.steady(c)
        assert b["thrust_n"][i] == s.thrust
        assert b["operating.v_inf"][i] == o["operating.v_inf"]
        for k in range(5):
            flap = h["root_loads"]["flap_bending"]["amplitude"][k]
            assert b[f"root_flap_bending_{k + 1}p_nm"][i] == flap
            assert b[f"tip_u_z_{k + 1}p_m"][i] == h["tip"]["u_z"]["amplitude"][k]
        assert b["def75_1p"][i] == h["def75"]["amplitude"][0]
        # The batch finds 10 modes about the steady state, as modes() by default.
        m = liftprop.modes(c)
        for j in range(6):
            assert b[f"mode_{j + 1}_hz"][i] == m.frequency_hz[j]


def test_warm_starts_change_results_only_within_tolerance(example):
    ov = [{"operating.v_inf": v} for v in np.linspace(5.0, 30.0, 12)]
    cold = liftprop.evaluate_batch(example, ov, chain=1)
    warm = liftprop.evaluate_batch(example, ov)
    for k in ("thrust_n", "root_flap_bending_1p_nm", "tip_u_z_m"):
        assert np.allclose(warm[k], cold[k], rtol=1e-6, atol=0), k


def test_one_failing_point_never_aborts_the_batch(example):
    ov = [{"operating.v_inf": 10.0}, {"blade.chord[0]": -1.0}, {"operating.v_inf": 20.0}]
    b = liftprop.evaluate_batch(example, ov)
    assert list(b["status"]) == ["ok", "failed", "ok"]
    assert b["error_kind"][1] == "invalid_case"
    assert "blade.chord[0]" in b["error_message"][1]
    assert b["error_kind"][0] is None
    assert np.isnan(b["thrust_n"][1]) and b["thrust_n"][0] > 0


def test_results_do_not_depend_on_threads(example):
    ov = [{"operating.v_inf": v} for v in np.linspace(5.0, 30.0, 20)]
    one = liftprop.evaluate_batch(example, ov, threads=1)
    two = liftprop.evaluate_batch(example, ov, threads=2)
    for k, v in one.items():
        if v.dtype == object:
            assert list(v) == list(two[k]), k
        else:
            assert np.array_equal(v, two[k], equal_nan=True), k


def test_steady_analysis_has_no_harmonic_columns(example):
    b = liftprop.evaluate_batch(example, [{"operating.v_inf": 10.0}], analysis="steady")
    assert "thrust_n" in b and "root_flap_bending_1p_nm" not in b


def test_threads_share_cases_and_results(example):
    want = liftprop.harmonic(example).to_dict()
    out, errors = [], []

    def work():
        try:
            out.append(liftprop.harmonic(example).to_dict())
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    ts = [threading.Thread(target=work) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors
    for d in out:
        d["elapsed_s"] = want["elapsed_s"]
        assert d == want


def test_the_interpreter_is_released_during_a_computation(example):
    ov = [{"operating.v_inf": v} for v in np.linspace(5.0, 30.0, 40)]
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    liftprop.evaluate_batch(example, ov, threads=1)
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # With the interpreter held, the counting thread could not run at all
    # while Rust computes; released, it ticks about once a millisecond.
    assert end - start > 0.02
    assert len(during) >= 5, (len(during), end - start)
