"""load -> save -> load of cedar files keeps every element, connection and parameter: the
shapes of real files that lost elements (CAREN's Convolutions with a summed kernel) or
changed (products, steps in groups), each on a small file of its own."""

from __future__ import annotations

import json

import numpy as np
from cedar_files import cedar_file, field

from intentio.dft import KernelConvolution, Product, load_cedar, save_cedar
from intentio.dft.cedar.compare import differences

GAUSS = "cedar.processing.sources.GaussInput"
SUM = "cedar.processing.steps.Sum"
CONVOLUTION = "cedar.processing.steps.Convolution"
MULTIPLY = "cedar.processing.ComponentMultiply"
TRANSFER = "cedar.processing.TransferFunction"


def gauss(name, sizes, amplitude, center, sigma):
    return GAUSS, {
        "name": name,
        "dimensionality": str(len(sizes)),
        "sizes": [str(s) for s in sizes],
        "amplitude": repr(amplitude),
        "centers": [str(center)] * len(sizes),
        "sigma": [repr(sigma)] * len(sizes),
    }


def profile(n, amplitude, center, sigma):
    return amplitude * np.exp(-0.5 * (np.arange(n) - center) ** 2 / sigma**2)


def out(name, sizes):
    """A field that copies its input (tau = dt = 1 ms, h = 0): activation = input."""
    return field(name, sizes=sizes, **{"time scale": "1", "resting level": "0"})


def round_trip(path, tmp_path, unknown="error"):
    first = load_cedar(path, unknown=unknown, seed=3)
    saved = save_cedar(first, tmp_path / "saved.json")
    return first, load_cedar(saved, unknown=unknown, seed=3), saved


def connections_into(saved, endpoint):
    document = json.loads(saved.read_text())
    return [c["source"] for c in document["connections"] if c["target"] == endpoint]


def summed_kernel_file(tmp_path, wired_to_salience=True):
    """CAREN's salience convolutions: a map convolved with the sum of two Gauss inputs."""
    steps = [
        gauss("map", (12,), 1.0, 4, 1.0),
        gauss("narrow", (5,), 1.0, 2, 0.7),
        gauss("wide", (5,), 0.5, 2, 2.0),
        (SUM, {"name": "kernel sum"}),
        (CONVOLUTION, {"name": "Convolution", "kernels": "", "convolution": {"mode": "Same"}}),
        out("salience", (12,)),
    ]
    wiring = [
        ("map.Gauss input", "Convolution.matrix"),
        ("narrow.Gauss input", "kernel sum.terms"),
        ("wide.Gauss input", "kernel sum.terms"),
        ("kernel sum.sum", "Convolution.kernel"),
        ("Convolution.result", "salience.input"),
    ][: None if wired_to_salience else -1]
    return cedar_file(tmp_path, steps, wiring, name=f"kernel{int(wired_to_salience)}.json")


def test_convolution_with_a_summed_kernel_survives_a_round_trip(tmp_path):
    first, second, saved = round_trip(summed_kernel_file(tmp_path), tmp_path)
    assert isinstance(first["Convolution"], KernelConvolution)
    assert differences(first, second) == []
    assert isinstance(second["Convolution"], KernelConvolution)
    # cedar's kernel slot takes one connection: the two kernels arrive through a Sum again
    (kernel,) = connections_into(saved, "Convolution.kernel")
    assert kernel.endswith(".sum") and len(connections_into(saved, kernel[:-4] + ".terms")) == 2
    kernel = profile(5, 1.0, 2, 0.7) + profile(5, 0.5, 2, 2.0)
    expected = np.convolve(profile(12, 1.0, 4, 1.0), kernel, mode="same")
    for arch in (first, second):
        arch.run(steps=2)
        np.testing.assert_allclose(arch["salience"].activation, expected, atol=1e-12)


def test_a_kernel_slot_with_two_connections_sums_them(tmp_path):
    """Files saved before the Sum step was written connect both kernels to the slot."""
    steps = [
        gauss("map", (12,), 1.0, 4, 1.0),
        gauss("narrow", (5,), 1.0, 2, 0.7),
        gauss("wide", (5,), 0.5, 2, 2.0),
        (CONVOLUTION, {"name": "Convolution", "kernels": ""}),
        out("salience", (12,)),
    ]
    wiring = [
        ("map.Gauss input", "Convolution.matrix"),
        ("narrow.Gauss input", "Convolution.kernel"),
        ("wide.Gauss input", "Convolution.kernel"),
        ("Convolution.result", "salience.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, wiring))
    arch.run(steps=2)
    kernel = profile(5, 1.0, 2, 0.7) + profile(5, 0.5, 2, 2.0)
    expected = np.convolve(profile(12, 1.0, 4, 1.0), kernel, mode="same")
    np.testing.assert_allclose(arch["salience"].activation, expected, atol=1e-12)


def test_product_role_does_not_depend_on_the_order_of_steps(tmp_path):
    """The ideomotor architecture's products: tf(y) * (a + b), the multiply written before
    the TransferFunction. tf's output is read each step, so the sum carries the product."""
    sigmoid = {"type": "cedar.aux.math.LinearTransferFunction", "factor": "2", "offset": "0"}
    steps = [
        (MULTIPLY, {"name": "product"}),
        gauss("a", (8,), 1.0, 2, 1.0),
        gauss("b", (8,), 0.5, 5, 1.0),
        (SUM, {"name": "a + b"}),
        gauss("y", (8,), 0.3, 4, 2.0),
        (TRANSFER, {"name": "tf", "function": sigmoid}),
        out("belief", (8,)),
    ]
    wiring = [
        ("a.Gauss input", "a + b.terms"),
        ("b.Gauss input", "a + b.terms"),
        ("y.Gauss input", "tf.input"),
        ("tf.sigmoided output", "product.operands"),
        ("a + b.sum", "product.operands"),
        ("product.product", "belief.input"),
    ]
    first, second, _ = round_trip(cedar_file(tmp_path, steps, wiring), tmp_path)
    assert not any(isinstance(e, Product) for e in first)
    assert differences(first, second) == []
    a, b = profile(8, 1.0, 2, 1.0), profile(8, 0.5, 5, 1.0)
    first.run(steps=2)
    np.testing.assert_allclose(first["belief"].activation, 2 * profile(8, 0.3, 4, 2.0) * (a + b))


def test_product_with_operands_read_each_step_keeps_its_carrier(tmp_path):
    """CAREN's CoS nodes: (node + node) * Gauss. Each node's path is written with its own
    multiply step; read back, the node still carries the product (not the Gauss)."""
    steps = [
        out("close", ()),
        out("open", ()),
        gauss("g", (6,), 1.0, 3, 1.0),
        (SUM, {"name": "either"}),
        (MULTIPLY, {"name": "gate"}),
        out("target", (6,)),
    ]
    wiring = [
        ("close.sigmoided activation", "either.terms"),
        ("open.sigmoided activation", "either.terms"),
        ("either.sum", "gate.operands"),
        ("g.Gauss input", "gate.operands"),
        ("gate.product", "target.input"),
    ]
    first, second, _ = round_trip(cedar_file(tmp_path, steps, wiring), tmp_path)
    assert {c.source.name for c in first.connections} == {"close", "open"}
    assert differences(first, second) == []


def test_several_inputs_of_a_single_connection_slot_arrive_through_a_sum(tmp_path):
    """A TransferFunction's input takes one connection in cedar; two engine connections are
    written as a Sum feeding it (a field's input is a collection: no Sum there)."""
    steps = [
        gauss("a", (6,), 1.0, 1, 1.0),
        gauss("b", (6,), 2.0, 4, 1.0),
        (SUM, {"name": "a + b"}),
        (TRANSFER, {"name": "tf"}),
        out("f", (6,)),
    ]
    wiring = [
        ("a.Gauss input", "a + b.terms"),
        ("b.Gauss input", "a + b.terms"),
        ("a + b.sum", "tf.input"),
        ("tf.sigmoided output", "f.input"),
        ("a.Gauss input", "f.input"),
        ("b.Gauss input", "f.input"),
    ]
    first, second, saved = round_trip(cedar_file(tmp_path, steps, wiring), tmp_path)
    assert differences(first, second) == []
    assert connections_into(saved, "tf.input") == ["tf [input] Sum.sum"]
    assert sorted(connections_into(saved, "f.input")) == [
        "a.Gauss input",
        "b.Gauss input",
        "tf.sigmoided output",
    ]


def test_unsupported_step_in_a_group_keeps_its_name(tmp_path):
    """Steps in groups are known by 'group.step'; the flat file written names them so."""
    group = {
        "steps": {
            "cedar.processing.steps.TCPReader": {"name": "reader", "port": "5"},
            "cedar.dynamics.NeuralField": out("f", (4,))[1],
        },
        "connections": [{"source": "reader.out", "target": "f.input"}],
    }
    path = cedar_file(tmp_path, [out("top", (4,))], groups={"robot": group})
    first, second, _ = round_trip(path, tmp_path, unknown="external")
    assert set(first.metadata["cedar_steps"]) == {"robot.reader"}
    assert differences(first, second) == []


def test_differences_name_what_changed(tmp_path):
    first = load_cedar(summed_kernel_file(tmp_path))
    second = load_cedar(summed_kernel_file(tmp_path, wired_to_salience=False))
    second["narrow"].amplitude = 2.0
    found = differences(first, second)
    assert any("'narrow'" in d and "2.0" in d for d in found)
    assert any("missing" in d and "'salience'" in d for d in found)
    assert differences(first, first) == []


def test_product_of_two_processed_operands_sums_each_operand_first(tmp_path):
    """CAREN's Component Multiply 38: (a + b) * (2 c), both operands processed. cedar
    multiplies the two operands; each operand is the sum of the paths through it."""
    steps = [
        gauss("a", (8,), 1.0, 2, 1.0),
        gauss("b", (8,), 0.5, 5, 1.0),
        gauss("c", (8,), 0.7, 4, 2.0),
        (SUM, {"name": "a + b"}),
        ("cedar.processing.StaticGain", {"name": "2c", "gain factor": "2"}),
        (MULTIPLY, {"name": "product"}),
        out("f", (8,)),
    ]
    wiring = [
        ("a.Gauss input", "a + b.terms"),
        ("b.Gauss input", "a + b.terms"),
        ("c.Gauss input", "2c.input"),
        ("a + b.sum", "product.operands"),
        ("2c.output", "product.operands"),
        ("product.product", "f.input"),
    ]
    first, second, _ = round_trip(cedar_file(tmp_path, steps, wiring), tmp_path)
    a, b, c = profile(8, 1.0, 2, 1.0), profile(8, 0.5, 5, 1.0), profile(8, 0.7, 4, 2.0)
    for arch in (first, second):
        arch.run(steps=2)
        np.testing.assert_allclose(arch["f"].activation, (a + b) * 2 * c, rtol=1e-12)
    assert isinstance(first["product"], Product) and first["product"].operands == 2
    assert differences(first, second) == []


def test_an_element_output_through_a_group_connector_is_read_each_step(tmp_path):
    """The kuka example: a TransferFunction's output leaves its group through a connector
    and multiplies a Sum; through the connector it is still an element's output."""
    sigmoid = {"type": "cedar.aux.math.LinearTransferFunction", "factor": "3", "offset": "0"}
    group = {
        "steps": {
            GAUSS: gauss("y", (6,), 0.5, 2, 1.0)[1],
            TRANSFER: {"name": "tf", "function": sigmoid},
        },
        "connections": [
            {"source": "y.Gauss input", "target": "tf.input"},
            {"source": "tf.sigmoided output", "target": "out.input"},
        ],
        "connectors": {"out": "false"},
    }
    steps = [
        gauss("a", (6,), 1.0, 1, 1.0),
        gauss("b", (6,), 0.5, 4, 1.0),
        (SUM, {"name": "a + b"}),
        (MULTIPLY, {"name": "product"}),
        out("f", (6,)),
    ]
    wiring = [
        ("a.Gauss input", "a + b.terms"),
        ("b.Gauss input", "a + b.terms"),
        ("a + b.sum", "product.operands"),
        ("inner.out", "product.operands"),
        ("product.product", "f.input"),
    ]
    path = cedar_file(tmp_path, steps, wiring, groups={"inner": group})
    first, second, _ = round_trip(path, tmp_path)
    assert not any(isinstance(e, Product) for e in first)
    assert differences(first, second) == []
    first.run(steps=2)
    a, b = profile(6, 1.0, 1, 1.0), profile(6, 0.5, 4, 1.0)
    np.testing.assert_allclose(first["f"].activation, 3 * profile(6, 0.5, 2, 1.0) * (a + b))


def test_a_product_built_in_python_round_trips(tmp_path):
    from intentio.dft import Architecture, GaussInput, NeuralField, StaticGain

    arch = Architecture(dt=1.0)
    for name, center in (("a", 2), ("b", 5)):
        arch.add(GaussInput(name, sizes=(8,), centers=(center,), sigmas=(1.0,)))
    arch.add(Product("product"))
    arch.add(NeuralField("f", sizes=(8,), tau=1.0, resting_level=0.0, input_noise_gain=0.0))
    arch.connect("a", "product", StaticGain(2.0), slot="operands")
    arch.connect("b", "product", StaticGain(3.0), slot="operands")
    arch.connect("product", "f")
    again = load_cedar(save_cedar(arch, tmp_path / "product.json"))
    assert again["product"].operands == 0
    assert differences(arch, again) == []
    again.run(steps=2)
    a, b = profile(8, 1.0, 2, 1.0), profile(8, 1.0, 5, 1.0)
    np.testing.assert_allclose(again["f"].activation, 6 * a * b, rtol=1e-12)
