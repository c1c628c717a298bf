"""cedar step types, each against a closed form or a hand computation.

Every file routes its step into a field ``out`` with ``tau = dt = 1 ms``, resting level 0 and
no noise or interaction, so after each step ``out`` holds exactly the input it received."""

from __future__ import annotations

import math

import numpy as np
import pytest
from cedar_files import Pairs, cedar_file, field

from intentio.dft import load_cedar
from intentio.dft.cedar.steps import supported_types

GAUSS = "cedar.processing.sources.GaussInput"
BOOST = "cedar.processing.sources.Boost"
CONST_VECTOR = "cedar.processing.ConstVector"


def out(sizes, name="out"):
    return field(name, sizes=sizes, **{"time scale": "1", "resting level": "0"})


def gauss(name="g", sizes=(10,), amplitude=1.0, centers=(4,), sigma=(2.0,)):
    return GAUSS, {
        "name": name,
        "dimensionality": str(len(sizes)),
        "sizes": [str(s) for s in sizes],
        "amplitude": repr(amplitude),
        "centers": [str(c) for c in centers],
        "sigma": [repr(s) for s in sigma],
    }


def gauss_values(sizes=(10,), amplitude=1.0, centers=(4,), sigma=(2.0,)):
    value = np.array(amplitude)
    for n, c, s in zip(sizes, centers, sigma):
        value = value[..., None] * np.exp(-0.5 * (np.arange(n) - c) ** 2 / s**2)
    return value


def run(tmp_path, steps, connections, steps_to_run=2, **top):
    arch = load_cedar(cedar_file(tmp_path, steps, connections, **top))
    arch.run(steps=steps_to_run)
    return arch


def test_transfer_function_applies_its_sigmoid(tmp_path):
    function = {"type": "cedar.aux.math.ExpSigmoid", "threshold": "0.08", "beta": "100"}
    steps = [
        gauss(amplitude=0.2),
        ("cedar.processing.TransferFunction", {"name": "tf", "function": function}),
        out((10,)),
    ]
    arch = run(
        tmp_path, steps, [("g.Gauss input", "tf.input"), ("tf.sigmoided output", "out.input")]
    )
    g = gauss_values(amplitude=0.2)
    np.testing.assert_allclose(arch["out"].activation, 1 / (1 + np.exp(-100 * (g - 0.08))))


def test_transfer_function_is_applied_to_the_sum_of_its_inputs(tmp_path):
    """A sigmoid of a sum is not the sum of sigmoids: the step sees both inputs at once."""
    function = {"type": "cedar.aux.math.HeavisideSigmoid", "threshold": "1.5", "beta": "1"}
    steps = [
        gauss("a", amplitude=1.0),
        gauss("b", amplitude=1.0),
        ("cedar.processing.TransferFunction", {"name": "tf", "function": function}),
        out((10,)),
    ]
    connections = [
        ("a.Gauss input", "tf.input"),
        ("b.Gauss input", "tf.input"),
        ("tf.sigmoided output", "out.input"),
    ]
    arch = run(tmp_path, steps, connections)
    expected = (2 * gauss_values() > 1.5).astype(float)
    np.testing.assert_array_equal(arch["out"].activation, expected)
    assert expected.sum() == 3  # samples 3, 4, 5 only


def test_semi_linear_transfer_function(tmp_path):
    function = {
        "type": "cedar.aux.math.SemiLinearTransferFunction",
        "threshold": "0.5",
        "beta": "2",
    }
    steps = [
        gauss(),
        ("cedar.processing.TransferFunction", {"name": "tf", "function": function}),
        out((10,)),
    ]
    arch = run(
        tmp_path, steps, [("g.Gauss input", "tf.input"), ("tf.sigmoided output", "out.input")]
    )
    g = gauss_values()
    np.testing.assert_allclose(arch["out"].activation, np.where(g < 0.5, 0.5, 0.5 + 2 * g))


def test_semi_linear_sigmoid_of_a_field_on_both_backends(tmp_path):
    sigmoid = {"type": "cedar.aux.math.SemiLinearSigmoid", "threshold": "0", "beta": "0.5"}
    steps = [
        gauss(amplitude=3.0),
        field("f", **{"time scale": "1", "resting level": "-1", "sigmoid": sigmoid}),
        out((10,)),
    ]
    connections = [("g.Gauss input", "f.input"), ("f.sigmoided activation", "out.input")]
    arch = run(tmp_path, steps, connections, steps_to_run=3)
    u = gauss_values(amplitude=3.0) - 1
    np.testing.assert_allclose(arch["out"].activation, np.where(u < 0, 0, 0.5 * u))


def test_resize_halves_by_averaging_neighbours_and_doubles_by_interpolating(tmp_path):
    ramp = np.arange(10.0) ** 2
    steps = [
        (
            CONST_VECTOR,
            {"name": "v", "number of vector entries": "10", "entries": [str(v) for v in ramp]},
        ),
        (
            "cedar.processing.Resize",
            {"name": "down", "output size": ["5"], "interpolation": "LINEAR"},
        ),
        ("cedar.processing.Resize", {"name": "up", "output size": ["20"]}),
        out((5,), "small"),
        out((20,), "big"),
    ]
    connections = [
        ("v.vector", "down.input"),
        ("down.output", "small.input"),
        ("v.vector", "up.input"),
        ("up.output", "big.input"),
    ]
    arch = run(tmp_path, steps, connections)
    np.testing.assert_allclose(arch["small"].activation, (ramp[0::2] + ramp[1::2]) / 2)
    # up-sampling: sample (i + 0.5) / 2 - 0.5, clamped to the ends
    x = np.clip((np.arange(20) + 0.5) / 2 - 0.5, 0, 9)
    np.testing.assert_allclose(arch["big"].activation, np.interp(x, np.arange(10), ramp))


def test_matrix_type_converter_passes_its_input_on(tmp_path):
    steps = [
        gauss(),
        ("cedar.processing.steps.MatrixTypeConverter", {"name": "c", "target type": "Double"}),
        out((10,)),
    ]
    arch = run(
        tmp_path, steps, [("g.Gauss input", "c.matrix"), ("c.converted matrix", "out.input")]
    )
    np.testing.assert_allclose(arch["out"].activation, gauss_values())


def test_space_to_rate_code_relaxes_to_the_centre_of_mass(tmp_path):
    steps = [
        gauss(sizes=(21,), amplitude=0.5, centers=(14,), sigma=(2.0,)),
        (
            "cedar.dynamics.SpaceToRateCode",
            {"name": "rate", "lowerLimit": "0", "upperLimit": "20", "tau": "100"},
        ),
        out(()),
    ]
    connections = [("g.Gauss input", "rate.input"), ("rate.output", "out.input")]
    arch = run(tmp_path, steps, connections, steps_to_run=50)
    g = gauss_values(sizes=(21,), amplitude=0.5, centers=(14,))
    s, o = g.sum(), g @ np.arange(21.0)
    # x_k = (o/s) (1 - (1 - s dt/tau)^k) from x_0 = 0
    expected = o / s * (1 - (1 - s / 100.0) ** 50)
    assert math.isclose(float(arch["out"].activation), expected, rel_tol=1e-9)
    assert abs(o / s - 14.0) < 0.01  # the Gaussian is cut by the border at 20


def test_rate_to_space_code_places_a_gaussian(tmp_path):
    steps = [
        (CONST_VECTOR, {"name": "v", "number of vector entries": "1", "entries": ["0.25"]}),
        (
            "cedar.dynamics.RateToSpaceCode",
            {
                "name": "space",
                "dimensionality": "1",
                "output sizes": ["20"],
                "sigma": ["2"],
                "lower limits": ["0"],
                "upper limits": ["1"],
                "amplitude": "3",
            },
        ),
        out((20,)),
    ]
    arch = run(tmp_path, steps, [("v.vector", "space.input"), ("space.output", "out.input")])
    centre = 20 * 0.25  # cedar: size * (r - lower) / (upper - lower)
    np.testing.assert_allclose(
        arch["out"].activation, 3 * np.exp(-0.5 * (np.arange(20) - centre) ** 2 / 4)
    )


def test_scalars_to_vector_and_back(tmp_path):
    steps = [
        (BOOST, {"name": "a", "strength": "2"}),
        (BOOST, {"name": "b", "strength": "3"}),
        ("cedar.processing.ScalarsToVector", {"name": "s2v", "number of vector entries": "3"}),
        ("cedar.processing.VectorToScalars", {"name": "v2s", "number of vector entries": "3"}),
        out((3,), "vector"),
        out((), "second"),
    ]
    connections = [
        ("a.boost", "s2v.scalar 0"),
        ("b.boost", "s2v.scalar 1"),
        ("s2v.vector", "vector.input"),
        ("s2v.vector", "v2s.input vector"),
        ("v2s.scalar 1", "second.input"),
    ]
    arch = run(tmp_path, steps, connections)
    np.testing.assert_array_equal(arch["vector"].activation, [2.0, 3.0, 0.0])
    assert float(arch["second"].activation) == 3.0


def test_box_input(tmp_path):
    steps = [
        (
            "cedar.processing.sources.BoxInput",
            {
                "name": "box",
                "dimensionality": "1",
                "sizes": ["10"],
                "amplitude": "2",
                "reference level": "-1",
                "widths": ["3"],
                "left bounds": ["2"],
            },
        ),
        out((10,)),
    ]
    arch = run(tmp_path, steps, [("box.box input", "out.input")])
    np.testing.assert_array_equal(arch["out"].activation, [-1, -1, 2, 2, 2, -1, -1, -1, -1, -1])


def test_matrix_slice_cuts_a_block(tmp_path):
    steps = [
        gauss(sizes=(6, 7), centers=(2, 3), sigma=(1.5, 2.0)),
        (
            "cedar.processing.MatrixSlice",
            {
                "name": "cut",
                "anchor type": "Absolute",
                "range lower": ["1", "2"],
                "range upper": ["4", "6"],
            },
        ),
        out((3, 4)),
    ]
    arch = run(tmp_path, steps, [("g.Gauss input", "cut.matrix"), ("cut.slice", "out.input")])
    g = gauss_values((6, 7), centers=(2, 3), sigma=(1.5, 2.0))
    np.testing.assert_allclose(arch["out"].activation, g[1:4, 2:6])


def test_const_vector_and_const_matrix(tmp_path):
    steps = [
        (CONST_VECTOR, {"name": "v", "number of vector entries": "4", "entries": ["1", "-2"]}),
        (
            "cedar.processing.sources.ConstMatrix",
            {"name": "m", "sizes": ["2", "3"], "value": "0.5"},
        ),
        out((4,), "vector"),
        out((2, 3), "matrix"),
    ]
    arch = run(tmp_path, steps, [("v.vector", "vector.input"), ("m.matrix", "matrix.input")])
    np.testing.assert_array_equal(arch["vector"].activation, [1, -2, 0, 0])
    np.testing.assert_array_equal(arch["matrix"].activation, np.full((2, 3), 0.5))


@pytest.mark.parametrize("norm, order", [("L2Norm", 2), ("L1Norm", 1), ("InfinityNorm", np.inf)])
def test_normalization(tmp_path, norm, order):
    steps = [
        gauss(amplitude=3.0),
        (
            "cedar.processing.Normalization",
            {"name": "n", "normalization type": norm, "normalized dimensions": ["true"]},
        ),
        out((10,)),
    ]
    arch = run(tmp_path, steps, [("g.Gauss input", "n.input"), ("n.normalized input", "out.input")])
    g = gauss_values(amplitude=3.0)
    np.testing.assert_allclose(arch["out"].activation, g / np.linalg.norm(g, order))


def test_spatial_template_is_one_on_its_preferred_offset(tmp_path):
    steps = [
        (
            "cedar.processing.sources.SpatialTemplate",
            {
                "name": "left of",
                "size x": "21",
                "size y": "21",
                "mu th": "0",
                "sigma th hor": "0.5",
                "mu r": repr(math.log(5)),
                "sigma r": "1",
            },
        ),
        out((21, 21)),
    ]
    arch = run(tmp_path, steps, [("left of.spatial pattern", "out.input")])
    u = arch["out"].activation
    assert math.isclose(u[15, 10], 1.0, rel_tol=1e-12)  # 5 samples along +x: th = 0, r = 5
    assert u[10, 10] == 0.0  # the centre
    # 5 samples along +y: th = pi/2, same r
    assert math.isclose(u[10, 15], math.exp(-0.5 * (math.pi / 2) ** 2 / 0.25), rel_tol=1e-12)


def test_add_constant_clamp_norm_and_scalar_division(tmp_path):
    steps = [
        gauss(amplitude=2.0),
        (BOOST, {"name": "four", "strength": "4"}),
        ("cedar.processing.steps.AddConstant", {"name": "plus", "constant": "0.5"}),
        (
            "cedar.processing.steps.Clamp",
            {"name": "clamp", "lower limit": "0.5", "upper limit": "1.5"},
        ),
        ("cedar.processing.Norm", {"name": "norm"}),
        ("cedar.processing.ScalarDivision", {"name": "div"}),
        out((10,), "plus out"),
        out((10,), "clamp out"),
        out((), "norm out"),
        out((10,), "div out"),
    ]
    connections = [
        ("g.Gauss input", "plus.input"),
        ("plus.output", "plus out.input"),
        ("g.Gauss input", "clamp.input"),
        ("clamp.thresholded input", "clamp out.input"),
        ("g.Gauss input", "norm.input"),
        ("norm.output", "norm out.input"),
        ("g.Gauss input", "div.matrix"),
        ("four.boost", "div.divisor"),
        ("div.result", "div out.input"),
    ]
    arch = run(tmp_path, steps, connections)
    g = gauss_values(amplitude=2.0)
    np.testing.assert_allclose(arch["plus out"].activation, g + 0.5)
    np.testing.assert_allclose(arch["clamp out"].activation, np.clip(g, 0.5, 1.5))
    assert math.isclose(float(arch["norm out"].activation), float(np.linalg.norm(g)))
    np.testing.assert_allclose(arch["div out"].activation, g / 4)


def test_matrix_padding(tmp_path):
    steps = [
        gauss(sizes=(5,), centers=(2,)),
        (
            "cedar.processing.MatrixPadding",
            {
                "name": "pad",
                "padding mode": "PadByBorder",
                "border size": ["2"],
                "border type": "Zero",
            },
        ),
        out((9,)),
    ]
    arch = run(tmp_path, steps, [("g.Gauss input", "pad.input"), ("pad.padded", "out.input")])
    np.testing.assert_allclose(arch["out"].activation, np.pad(gauss_values((5,), centers=(2,)), 2))


def test_product_of_two_processed_operands(tmp_path):
    steps = [
        gauss(),
        ("cedar.processing.StaticGain", {"name": "two", "gain factor": "2"}),
        ("cedar.processing.StaticGain", {"name": "three", "gain factor": "3"}),
        ("cedar.processing.ComponentMultiply", {"name": "m"}),
        out((10,)),
    ]
    connections = [
        ("g.Gauss input", "two.input"),
        ("g.Gauss input", "three.input"),
        ("two.output", "m.operands"),
        ("three.output", "m.operands"),
        ("m.product", "out.input"),
    ]
    arch = run(tmp_path, steps, connections)
    np.testing.assert_allclose(arch["out"].activation, 6 * gauss_values() ** 2)


def test_activation_as_output_is_accepted(tmp_path):
    steps = [
        gauss(),
        field("f", **{"activation as output": "true", "time scale": "1", "resting level": "0"}),
        out((10,)),
    ]
    connections = [("g.Gauss input", "f.input"), ("f.activation", "out.input")]
    arch = run(tmp_path, steps, connections, steps_to_run=3)
    np.testing.assert_allclose(arch["out"].activation, gauss_values())


# -- every row of the table: a file with the step loads, saves and loads back the same ----------
EXAMPLES = {
    "cedar.dynamics.NeuralField": (
        [("sizes", ["10"])],
        ["g.Gauss input -> X.input", "X.sigmoided activation"],
    ),
    "cedar.dynamics.Preshape": ([("sizes", ["10"])], ["g.Gauss input -> X.input", "X.activation"]),
    GAUSS: ([("sizes", ["10"]), ("centers", ["3"]), ("sigma", ["2"])], ["X.Gauss input"]),
    BOOST: ([("strength", "2")], ["X.boost"]),
    "cedar.processing.sources.BoxInput": (
        [("sizes", ["10"]), ("dimensionality", "1"), ("widths", ["2"]), ("left bounds", ["3"])],
        ["X.box input"],
    ),
    "cedar.processing.sources.ConstMatrix": (
        [("sizes", ["10", "1"]), ("value", "2")],
        ["X.matrix"],
    ),
    CONST_VECTOR: ([("number of vector entries", "10"), ("entries", ["1", "2"])], ["X.vector"]),
    "cedar.processing.sources.SpatialTemplate": (
        [("size x", "10"), ("size y", "1")],
        ["X.spatial pattern"],
    ),
    "cedar.processing.StaticGain": (
        [("gain factor", "2")],
        ["g.Gauss input -> X.input", "X.output"],
    ),
    "cedar.processing.Projection": (
        [("dimension mapping", Pairs([("0", "0")])), ("output dimension sizes", ["10"])],
        ["g.Gauss input -> X.input", "X.output"],
    ),
    "cedar.processing.steps.Convolution": (
        [
            (
                "kernels",
                Pairs(
                    [
                        (
                            "cedar.aux.kernel.Gauss",
                            {"dimensionality": "1", "sigmas": ["1"], "amplitude": "1"},
                        )
                    ]
                ),
            )
        ],
        ["g.Gauss input -> X.matrix", "X.result"],
    ),
    "cedar.processing.Flip": (
        [("flipped dimensions", ["true"])],
        ["g.Gauss input -> X.input", "X.output"],
    ),
    "cedar.processing.steps.Sum": ([], ["g.Gauss input -> X.terms", "X.sum"]),
    "cedar.processing.steps.MatrixTypeConverter": (
        [],
        ["g.Gauss input -> X.matrix", "X.converted matrix"],
    ),
    "cedar.processing.ComponentMultiply": (
        [],
        ["g.Gauss input -> X.operands", "b.boost -> X.operands", "X.product"],
    ),
    "cedar.processing.Resize": (
        [("output size", ["10"])],
        ["g.Gauss input -> X.input", "X.output"],
    ),
    "cedar.processing.MatrixSlice": (
        [("range lower", ["0"]), ("range upper", ["10"])],
        ["g.Gauss input -> X.matrix", "X.slice"],
    ),
    "cedar.processing.MatrixPadding": (
        [("border size", ["0"])],
        ["g.Gauss input -> X.input", "X.padded"],
    ),
    "cedar.processing.ScalarsToVector": (
        [("number of vector entries", "10")],
        ["b.boost -> X.scalar 3", "X.vector"],
    ),
    "cedar.processing.VectorToScalars": (
        [("number of vector entries", "10")],
        ["g.Gauss input -> X.input vector", "X.scalar 3"],
    ),
    "cedar.processing.TransferFunction": ([], ["g.Gauss input -> X.input", "X.sigmoided output"]),
    "cedar.processing.steps.AddConstant": (
        [("constant", "1")],
        ["g.Gauss input -> X.input", "X.output"],
    ),
    "cedar.processing.steps.Clamp": ([], ["g.Gauss input -> X.input", "X.thresholded input"]),
    "cedar.processing.Norm": ([], ["g.Gauss input -> X.input", "X.output"]),
    "cedar.processing.Normalization": ([], ["g.Gauss input -> X.input", "X.normalized input"]),
    "cedar.processing.ScalarDivision": (
        [],
        ["g.Gauss input -> X.matrix", "b.boost -> X.divisor", "X.result"],
    ),
    "cedar.dynamics.RateToSpaceCode": (
        [("dimensionality", "1"), ("output sizes", ["10"])],
        ["b.boost -> X.input", "X.output"],
    ),
    "cedar.dynamics.RateMatrixToSpaceCode": (
        [("number of bins", "1")],
        ["g.Gauss input -> X.bin map", "X.output"],
    ),
    "IterativeBoost": ([("Boost Step", "0.1")], ["b.boost -> X.ready", "X.boost"]),
    "cedar.dynamics.HebbianConnection": (
        [("source dimension", "0"), ("source sizes", ""), ("target sizes", ["10"])],
        ["g.Gauss input -> X.target field", "b.boost -> X.source node", "X.learned output"],
    ),
    "cedar.dynamics.SpaceToRateCode": ([], ["g.Gauss input -> X.input", "X.output"]),
}


def test_every_table_row_has_a_round_trip_example():
    assert {row.name for row in supported_types()} == set(EXAMPLES)


NODE_OUTPUTS = {
    "IterativeBoost",
    BOOST,
    "cedar.processing.Norm",
    "cedar.dynamics.SpaceToRateCode",
    "cedar.processing.VectorToScalars",
}
MATRIX_OUTPUTS = {
    "cedar.dynamics.RateMatrixToSpaceCode",
    "cedar.processing.sources.ConstMatrix",
    "cedar.processing.sources.SpatialTemplate",
}


@pytest.mark.filterwarnings("ignore::intentio.dft.UnconnectedSourceWarning")
@pytest.mark.parametrize("row", supported_types(), ids=lambda r: r.short_name)
def test_round_trip_of_every_step_type(row, tmp_path):
    from intentio.dft import save_cedar

    params, wiring = EXAMPLES[row.name]
    shape = () if row.name in NODE_OUTPUTS else (10, 1) if row.name in MATRIX_OUTPUTS else (10,)
    steps = [
        gauss(amplitude=0.5, centers=(3,)),
        (BOOST, {"name": "b", "strength": "1"}),
        (row.name, Pairs([("name", "X"), *params])),
        out(shape),
    ]
    connections = [tuple(w.split(" -> ")) for w in wiring[:-1]] + [(wiring[-1], "out.input")]
    first = load_cedar(cedar_file(tmp_path, steps, connections))
    second = load_cedar(save_cedar(first, tmp_path / "again.json"))
    assert [e.describe() for e in first] == [e.describe() for e in second]
    first.run(steps=5)
    second.run(steps=5)
    assert np.any(first["out"].activation != 0)
    np.testing.assert_array_equal(first["out"].activation, second["out"].activation)


def test_linear_transfer_function_of_a_field(tmp_path):
    sigmoid = {"type": "cedar.aux.math.LinearTransferFunction", "factor": "2", "offset": "0.5"}
    steps = [
        gauss(amplitude=3.0),
        field("f", **{"time scale": "1", "resting level": "-1", "sigmoid": sigmoid}),
        out((10,)),
    ]
    connections = [("g.Gauss input", "f.input"), ("f.sigmoided activation", "out.input")]
    arch = run(tmp_path, steps, connections, steps_to_run=3)
    np.testing.assert_allclose(arch["out"].activation, 2 * (gauss_values(amplitude=3.0) - 1) + 0.5)


def test_convolution_with_a_processed_kernel(tmp_path):
    """The kernel of a Convolution comes through a StaticGain: the step convolves two signals
    each step (same size, kernel centred at size // 2, zero border)."""
    steps = [
        (
            CONST_VECTOR,
            {
                "name": "x",
                "number of vector entries": "6",
                "entries": ["0", "1", "0", "0", "2", "0"],
            },
        ),
        (CONST_VECTOR, {"name": "k", "number of vector entries": "3", "entries": ["1", "2", "3"]}),
        ("cedar.processing.StaticGain", {"name": "half", "gain factor": "0.5"}),
        ("cedar.processing.steps.Convolution", {"name": "conv", "kernels": ""}),
        out((6,)),
    ]
    connections = [
        ("x.vector", "conv.matrix"),
        ("k.vector", "half.input"),
        ("half.output", "conv.kernel"),
        ("conv.result", "out.input"),
    ]
    arch = run(tmp_path, steps, connections)
    x, k = np.array([0, 1, 0, 0, 2, 0.0]), 0.5 * np.array([1, 2, 3.0])
    np.testing.assert_allclose(arch["out"].activation, np.convolve(x, k, mode="same"))


def test_single_sample_outputs_feed_nodes(tmp_path):
    """cedar's 1x1 matrices are 0-D: a one-entry vector drives a node."""
    steps = [
        (CONST_VECTOR, {"name": "v", "number of vector entries": "1", "entries": ["2.5"]}),
        ("cedar.processing.StaticGain", {"name": "gain", "gain factor": "2"}),
        out(()),
    ]
    arch = run(tmp_path, steps, [("v.vector", "gain.input"), ("gain.output", "out.input")])
    assert float(arch["out"].activation) == 5.0


def test_projection_takes_mapped_sizes_from_its_input(tmp_path):
    """cedar ignores 'output dimension sizes' for mapped dimensions: they keep the input's."""
    steps = [
        gauss(sizes=(4, 6, 5), centers=(1, 2, 3), sigma=(1.0, 1.0, 1.0)),
        (
            "cedar.processing.Projection",
            {
                "name": "p",
                "dimension mapping": Pairs([("0", "4294967295"), ("1", "1"), ("2", "0")]),
                "output dimensionality": "2",
                "output dimension sizes": ["6", "5"],
                "compression type": "SUM",
            },
        ),
        out((5, 6)),
    ]
    arch = run(tmp_path, steps, [("g.Gauss input", "p.input"), ("p.output", "out.input")])
    g = gauss_values((4, 6, 5), centers=(1, 2, 3), sigma=(1.0, 1.0, 1.0))
    np.testing.assert_allclose(arch["out"].activation, g.sum(axis=0).T)


def test_projection_mapping_that_cedar_refuses_is_refused(tmp_path):
    from intentio.dft import CedarFormatError

    steps = [
        gauss(sizes=(4, 6), centers=(1, 2), sigma=(1.0, 1.0)),
        (
            "cedar.processing.Projection",
            {
                "name": "p",
                "dimension mapping": Pairs([("0", "0"), ("1", "0")]),
                "output dimensionality": "1",
                "output dimension sizes": ["4"],
            },
        ),
        out((4,)),
    ]
    path = cedar_file(tmp_path, steps, [("g.Gauss input", "p.input"), ("p.output", "out.input")])
    with pytest.raises(CedarFormatError, match=r"step 'p'.*drop exactly 1 input dimension"):
        load_cedar(path)


def test_rate_matrix_to_space_code_puts_each_value_in_its_bin(tmp_path):
    steps = [
        (
            CONST_VECTOR,
            {
                "name": "map",
                "number of vector entries": "4",
                "entries": ["0", "0.5", "1.2", "0.26"],
            },
        ),
        (
            CONST_VECTOR,
            {"name": "values", "number of vector entries": "4", "entries": ["1", "2", "3", "4"]},
        ),
        (
            "cedar.dynamics.RateMatrixToSpaceCode",
            {"name": "bins", "number of bins": "5", "lower limit": "0", "upper limit": "1"},
        ),
        out((4, 5)),
    ]
    connections = [
        ("map.vector", "bins.bin map"),
        ("values.vector", "bins.values"),
        ("bins.output", "out.input"),
    ]
    arch = run(tmp_path, steps, connections)
    expected = np.zeros((4, 5))
    expected[0, 0], expected[1, 2], expected[3, 1] = 1, 2, 4  # 1.2 is outside [0, 1]
    np.testing.assert_array_equal(arch["out"].activation, expected)


def test_iterative_boost_ramps_while_ready_and_holds_at_a_peak(tmp_path):
    steps = [
        (BOOST, {"name": "ready", "strength": "1"}),
        (BOOST, {"name": "peak", "strength": "1", "active": "false"}),
        ("IterativeBoost", {"name": "ib", "Boost Step": "0.1", "Boost Limit": "0.55"}),
        out(()),
    ]
    connections = [
        ("ready.boost", "ib.ready"),
        ("peak.boost", "ib.peak stop"),
        ("ib.boost", "out.input"),
    ]
    arch = run(tmp_path, steps, connections, steps_to_run=3)
    assert math.isclose(float(arch["out"].activation), 0.3)
    arch["peak"].active = True  # a peak stops the ramp
    arch.run(steps=3)
    assert math.isclose(float(arch["ib"].output), 0.3)
    arch["peak"].active = False
    arch.run(steps=5)
    assert float(arch["ib"].output) == 0.55  # capped at the limit
    arch["ready"].active = False
    arch.run(steps=1)
    assert float(arch["ib"].output) == 0.0


def test_reset_replays_noise_and_processing_state(tmp_path):
    steps = [
        gauss(sizes=(21,), amplitude=0.5, centers=(14,), sigma=(2.0,)),
        field("noisy", sizes=(21,), **{"input noise gain": "0.5"}),
        ("cedar.dynamics.SpaceToRateCode", {"name": "rate", "upperLimit": "20", "tau": "50"}),
        out(()),
    ]
    connections = [
        ("g.Gauss input", "noisy.input"),
        ("noisy.sigmoided activation", "rate.input"),
        ("rate.output", "out.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, connections), seed=3)
    arch.run(steps=40)
    first = (arch["noisy"].activation.copy(), float(arch["out"].activation))
    arch.reset()
    arch.run(steps=40)
    np.testing.assert_array_equal(arch["noisy"].activation, first[0])
    assert float(arch["out"].activation) == first[1]
