"""Sub-networks stepped on threads of their own, and one network sharing each step between
threads: the same run as on one thread."""

from __future__ import annotations

import time
from concurrent.futures import Future

import numpy as np
import pytest

from intentio.dft import (
    Architecture,
    ComponentMultiply,
    FieldConvolution,
    Flip,
    GaussInput,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)
from intentio.dft.errors import ParameterError
from intentio.dft.memory import Preshape
from intentio.dft.partitions import (
    COUPLED_MIN_COST,
    NUMPY_COST,
    connected_components,
    coupled_parts,
    independent_parts,
)
from intentio.dft.sources import TimedBoost

pytest.importorskip("numba")


@pytest.fixture(autouse=True)
def once(backend):
    if backend != "numpy":
        pytest.skip("this module compares both backends itself")


def two_networks(backend: str, threads: int | None, seed: int = 5) -> Architecture:
    """Two unconnected sub-networks with the same element types, added in turn, so that the
    noise row of one step (laid out stack by stack) alternates between them."""
    arch = Architecture(dt=2.0, seed=seed, backend=backend, threads=threads)
    for prefix, size in (("a", 80), ("b", 60)):
        arch.add(
            NeuralField(
                f"{prefix}.line",
                sizes=(size,),
                tau=20.0,
                input_noise_gain=0.8,
                global_inhibition=-0.05,
                lateral_kernels=[GaussKernel(4.0, sigmas=(3.0,))],
            )
        )
    for prefix in ("a", "b"):
        for i in range(3):
            arch.add(NeuralField(f"{prefix}.node{i}", tau=30.0, input_noise_gain=0.5,
                                 lateral_kernels=[GaussKernel(2.0, sigmas=())]))  # fmt: skip
    for prefix, size, centre in (("a", 80, 20.0), ("b", 60, 40.0)):
        line, trace = (
            arch[f"{prefix}.line"],
            arch.add(Preshape(f"{prefix}.trace", sizes=(size,), tau_build=50.0, tau_decay=500.0)),
        )
        cue = arch.add(GaussInput(f"{prefix}.cue", sizes=(size,), amplitude=6.0,
                                  centers=(centre,), sigmas=(3.0,)))  # fmt: skip
        go = arch.add(TimedBoost(f"{prefix}.go", strength=3.0, start=10.0, end=80.0))
        arch.connect(cue, line, ComponentMultiply(f"{prefix}.line"), StaticGain(0.3))
        arch.connect(cue, line)
        arch.connect(line, trace)
        arch.connect(trace, line, Flip((0,)), StaticGain(0.5))
        arch.connect(go, f"{prefix}.node0", StaticGain(2.0))
        arch.connect(f"{prefix}.node0", f"{prefix}.node1", StaticGain(1.5))
        arch.connect(f"{prefix}.node1", f"{prefix}.node2", StaticGain(-1.0))
        arch.connect(f"{prefix}.node0", line, Projection((), (size,)), StaticGain(1.0))
        arch.connect(line, f"{prefix}.node2", Projection((None,), (), "max"), StaticGain(2.0))
        arch.connect(f"{prefix}.node2", trace, slot="peak detector")
        weights = np.random.default_rng(size).uniform(-0.1, 0.1, (size, size))
        arch.connect(line, line, WeightMatrix(weights))
    return arch


def test_two_unconnected_networks_on_two_threads_step_as_on_one_and_as_the_reference():
    on_two, on_one = two_networks("numba", 2), two_networks("numba", 1)
    reference = two_networks("numpy", None)
    for arch in (on_two, on_one, reference):
        arch.run(steps=150)
    assert (on_two._stepper.parts, on_one._stepper.parts) == (2, 1)
    # the noise row alternates between the parts: each reads two runs of columns
    assert [len(c) for c in on_two._stepper.noise_columns] == [2, 2]
    for a, b, r in zip(on_two, on_one, reference):
        np.testing.assert_array_equal(np.asarray(a.output), np.asarray(b.output), err_msg=a.name)
        np.testing.assert_allclose(np.asarray(a.output), np.asarray(r.output), atol=1e-9,
                                   err_msg=a.name)  # fmt: skip
    assert on_two.noise.position == on_one.noise.position == reference.noise.position
    assert min(np.max(on_two[f"{p}.line"].activation) for p in "ab") > 3.0  # peaks formed
    assert min(np.max(on_two[f"{p}.trace"].activation) for p in "ab") > 0.002  # traces grew


def lines_with_one_stack(threads: int | None, globals_=(-0.05, -0.05, -0.02)) -> Architecture:
    """Three unconnected 1-D fields of one stack (BLAS laterals), cut 1 + 2 on two threads."""
    arch = Architecture(dt=1.0, seed=2, backend="numba", threads=threads)
    for i, c_glob in enumerate(globals_):
        line = arch.add(
            NeuralField(
                f"line{i}",
                sizes=(70,),
                tau=15.0,
                input_noise_gain=0.6,
                global_inhibition=c_glob,
                lateral_kernels=[GaussKernel(5.0, sigmas=(3.0,)), GaussKernel(-1.0, sigmas=(9.0,))],
                convolution="dense",
            )
        )
        cue = GaussInput(f"cue{i}", sizes=(70,), amplitude=5.0, centers=(20 + 10 * i,), sigmas=(3,))
        arch.add(cue) >> line
    return arch


@pytest.mark.parametrize("globals_", [(-0.05, -0.05, -0.02), (-0.05, -0.05, -0.05)])
def test_a_stack_cut_between_threads_agrees_with_the_whole_stack_to_rounding(globals_):
    """A stack of fields with a BLAS lateral cut between threads: the global inhibition is
    folded into the kernel as for the whole stack (the same ops as on one thread), and the
    numbers agree to rounding (BLAS may round a row by its place in the product)."""
    on_two, on_one = lines_with_one_stack(2, globals_), lines_with_one_stack(1, globals_)
    on_two.run(steps=300)
    on_one.run(steps=300)
    assert sorted(len(b.fields) for b in on_two._stepper.blocks) == [1, 2]
    globals_ops = [
        int(np.sum(s.ops[:, 0] == s.p.k.GLOBAL)) for s in (on_two._stepper, on_one._stepper)
    ]
    assert globals_ops[0] == globals_ops[1] == (0 if len(set(globals_)) == 1 else 3)
    for a, b in zip(on_two, on_one):
        np.testing.assert_allclose(np.asarray(a.output), np.asarray(b.output), rtol=0,
                                   atol=1e-12, err_msg=a.name)  # fmt: skip
    assert np.max(on_two["line0"].activation) > 0  # a peak


def test_an_interrupted_wait_lets_every_part_finish_its_block(monkeypatch):
    """Ctrl-C while the caller waits for the parts: no part writes after ``run`` returns, and
    the state, step count and stream are those of whole steps."""
    arch = two_networks("numba", 2)
    arch.run(steps=1)
    wait = Future.result
    calls = {"n": 0}

    def interrupted(job, timeout=None):
        calls["n"] += 1
        if calls["n"] == 3:  # the first wait of the second block
            raise KeyboardInterrupt
        return wait(job, timeout)

    monkeypatch.setattr(Future, "result", interrupted)
    with pytest.raises(KeyboardInterrupt):
        arch.run(steps=64 * 5)
    monkeypatch.undo()
    assert arch.step_count == 1 + 2 * 64  # the interrupted block was finished and counted
    states = [np.array(e.activation) for e in arch if e.has_state]
    time.sleep(0.1)
    for state, e in zip(states, (e for e in arch if e.has_state)):
        np.testing.assert_array_equal(state, np.asarray(e.activation), err_msg=e.name)
    reference = two_networks("numba", 1)
    reference.run(steps=arch.step_count)
    for a, b in zip(reference, arch):
        np.testing.assert_array_equal(np.asarray(a.output), np.asarray(b.output), err_msg=a.name)
    assert arch.noise.position == reference.noise.position
    arch.run(steps=10)  # and it goes on
    reference.run(steps=10)
    np.testing.assert_array_equal(arch["b.line"].output, reference["b.line"].output)


def test_components_follow_every_kind_of_link():
    arch = two_networks("numba", 2)
    components = connected_components(arch)
    assert [sorted({name.split(".")[0] for name in c}) for c in components] == [["a"], ["b"]]
    arch.add(NeuralField("loner"))
    assert len(connected_components(arch)) == 3
    # a coupling that reads another element's output joins its element to the target's
    arch.connect("b.node0", "b.node1", ComponentMultiply("loner"))
    assert sorted(map(len, connected_components(arch))) == [7, 8]  # a, then b + loner
    arch.connect("a.node1", "b.node2")
    assert len(connected_components(arch)) == 1


def test_parts_are_contiguous_balanced_and_only_used_when_they_pay():
    arch = Architecture()
    for i in range(10):
        arch.add(NeuralField(f"f{i}", sizes=(100,)))
    part_of = independent_parts(arch, 2)
    assert [part_of[f"f{i}"] for i in range(10)] == [0] * 5 + [1] * 5
    assert set(independent_parts(arch, 3).values()) == {0, 1, 2}
    lopsided = Architecture()
    lopsided.add(NeuralField("big", sizes=(1000,)))
    for i in range(5):
        lopsided.add(NeuralField(f"node{i}"))
    assert set(independent_parts(lopsided, 2).values()) == {0}


def test_threads_must_be_a_whole_number():
    with pytest.raises(ParameterError, match="threads must be a whole number >= 1"):
        Architecture(threads=0)
    arch = Architecture(threads=2)
    arch.threads = None
    assert arch.threads is None


def one_large_network(threads: int | None, numpy_reads_timed: bool = False) -> Architecture:
    """One connected network with numpy code between the interpreter's calls (a field
    convolution) and every kind of link the shared step must keep in order: planes with
    Mexican hats, a timed boost read by all, a trace, a read of an activation, a stack of
    lines whose lateral is one matrix product, node-to-node gains."""
    arch = Architecture(dt=2.0, seed=11, backend="numba", threads=threads)
    hat = [GaussKernel(6.0, sigmas=(2.0, 2.0)), GaussKernel(-2.0, sigmas=(4.0, 4.0))]
    for i in range(5):
        arch.add(NeuralField(f"plane{i}", sizes=(90, 90), tau=20.0 + 5 * i, input_noise_gain=0.4,
                             lateral_kernels=hat, convolution="separable"))  # fmt: skip
        cue = GaussInput(f"cue{i}", sizes=(90, 90), amplitude=6.0, centers=(20 + 10 * i, 45),
                         sigmas=(4.0, 4.0))  # fmt: skip
        arch.add(cue) >> arch[f"plane{i}"]
    for i in range(4):
        arch.connect(f"plane{i}", f"plane{i + 1}", StaticGain(0.5))
    arch.connect("plane4", "plane0", FieldConvolution("plane1", flip=True), StaticGain(0.001))
    arch.connect("plane2", "plane3", StaticGain(-0.2), read="activation")
    go = arch.add(TimedBoost("go", strength=3.0, start=10.0, end=60.0))
    for i in range(3):
        line = arch.add(NeuralField(f"line{i}", sizes=(90,), tau=15.0, input_noise_gain=0.6,
                                    lateral_kernels=[GaussKernel(5.0, sigmas=(3.0,))],
                                    convolution="dense"))  # fmt: skip
        arch.connect(f"plane{i}", line, Projection((0, None), (90,), "max"))
        arch.connect(go, line, Projection((), (90,)))
    trace = arch.add(Preshape("trace", sizes=(90, 90), tau_build=40.0, tau_decay=400.0))
    arch.connect("plane0", trace)
    arch.connect(trace, "plane3", StaticGain(0.5))
    arch.connect("plane4", trace, Projection((None, None), (), "max"), slot="peak detector",
                 read="activation")  # fmt: skip
    arch.add(NeuralField("node", tau=30.0, lateral_kernels=[GaussKernel(2.0, sigmas=())]))
    arch.connect(go, "node", StaticGain(2.0))
    arch.connect("node", "plane4", Projection((), (90, 90)))
    arch.connect("line2", "node", Projection((None,), (), "max"), StaticGain(1.0))
    if numpy_reads_timed:  # numpy code that must run before the step sets the boost
        arch.connect("plane1", "plane2", FieldConvolution("plane3"), ComponentMultiply("go"),
                     StaticGain(1e-4))  # fmt: skip
    return arch


@pytest.mark.parametrize("numpy_reads_timed", [False, True])
def test_one_large_network_shares_its_steps_between_threads_bit_for_bit(numpy_reads_timed):
    on_two = one_large_network(2, numpy_reads_timed)
    on_one = one_large_network(1, numpy_reads_timed)
    on_two.run(steps=60)
    on_one.run(steps=60)
    shared, alone = on_two._stepper, on_one._stepper
    assert (shared.coupled, shared.parts, alone.parts) == (True, 2, 1)
    # the numpy code runs after the sources, unless some of it reads the timed boost
    assert shared.numpy_after_sources != numpy_reads_timed
    parts = {shared.part_of[name] for name in ("plane0", "plane1", "plane2", "plane3", "plane4")}
    assert parts == {0, 1}  # the planes are shared out
    # the fields numpy code writes into are on the calling thread, which runs that code
    assert shared.part_of["plane0"] == 0
    assert shared.ext and all(shared.part_of[name] == 0 for name in shared.ext)
    assert shared.part_of["plane2"] == shared.part_of["plane3"]  # reads its activation
    assert shared.part_of["trace"] == shared.part_of["plane4"]  # its gate reads plane4's
    assert len({shared.part_of[f"line{i}"] for i in range(3)}) == 1  # one matrix product
    for a, b in zip(on_two, on_one):
        np.testing.assert_array_equal(np.asarray(a.output), np.asarray(b.output), err_msg=a.name)
        if a.has_state:
            np.testing.assert_array_equal(a.activation, b.activation, err_msg=a.name)
    assert on_two.noise.position == on_one.noise.position
    assert np.max(on_two["plane0"].activation) > 0 and np.max(on_two["trace"].activation) > 0.01
    on_two.run(steps=5)  # the time goes on the same way
    on_one.run(steps=5)
    np.testing.assert_array_equal(on_two["line0"].activation, on_one["line0"].activation)


def test_a_small_network_keeps_its_steps_on_one_thread():
    arch = Architecture(threads=2, backend="numba")
    arch.add(NeuralField("a", sizes=(50, 50), lateral_kernels=[GaussKernel(2.0, sigmas=(2, 2))]))
    arch.add(NeuralField("b", sizes=(50, 50)))
    arch.connect("a", "b", FieldConvolution("a"))
    assert set(coupled_parts(arch, 2).values()) == {0}
    arch.run(steps=2)
    assert not arch._stepper.coupled and arch._stepper.parts == 1


def test_coupled_parts_deal_out_the_largest_first_and_keep_groups_together():
    arch = Architecture()
    side = int(np.sqrt(COUPLED_MIN_COST / 20)) + 1
    kernel = GaussKernel(1.0, sigmas=(2.0, 2.0))
    for name, kernels in (("big", 2), ("mid", 1), ("small1", 0), ("small2", 0)):
        arch.add(NeuralField(name, sizes=(side, side), lateral_kernels=[kernel] * kernels))
    arch.add(NeuralField("node"))
    arch.connect("big", "mid")
    arch.connect("mid", "small1")
    arch.connect("small1", "small2", read="activation")
    part_of = coupled_parts(arch, 2)
    assert part_of["big"] != part_of["mid"] and part_of["small1"] == part_of["small2"]
    assert part_of["small1"] == part_of["mid"]  # the lighter thread takes the pair
    together = coupled_parts(arch, 2, together=[["big", "mid"]])
    assert together["big"] == together["mid"] != together["small1"]
    assert set(coupled_parts(arch, 1).values()) == {0}


def test_fields_fed_by_numpy_code_stay_on_the_calling_thread_with_a_head_start():
    arch = Architecture()
    side = int(np.sqrt(COUPLED_MIN_COST / 8)) + 1
    for name in ("a", "b", "c", "d"):
        arch.add(NeuralField(name, sizes=(side, side)))
    for source, target in (("a", "b"), ("b", "c"), ("c", "d")):
        arch.connect(source, target)
    cost = side * side * 4  # 3 per sample and one incoming connection
    assert sorted(coupled_parts(arch, 2).values()) == [0, 0, 1, 1]
    # "d" fed by numpy code on thread 0; that code's cost (a head start) puts the rest on 1
    samples = {"d": (2 * cost) // NUMPY_COST + 1}
    part_of = coupled_parts(arch, 2, numpy_samples=samples)
    assert part_of["d"] == 0 and {part_of[n] for n in "abc"} == {1}
    part_of = coupled_parts(arch, 2, numpy_samples={"a": 1})  # a small head start
    assert part_of["a"] == 0 and sorted(part_of.values()) == [0, 0, 1, 1]
