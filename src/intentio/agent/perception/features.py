"""The feature half of perception: cue fields and retinal guidance, attention at the fovea
(FVF), the attended colour, shape and height, and the match / mismatch / search CoS nodes.
See :mod:`.network` for the whole picture and ``PerceptionParameters`` for the arithmetic."""

from __future__ import annotations

from intentio.dft import ComponentMultiply, Convolution, ExpSigmoid, GaussKernel, Projection
from intentio.world.palette import SHAPES

from .parts import Parts, expand, gain, gauss


def add_cues(b: Parts) -> None:
    """Search intention, cue fields and the retinal guidance map (cue x features)."""
    p, periphery = b.p, b.p.periphery
    b.node("search")
    b.field("cue_colour", (p.hue_samples,), border="cyclic")
    b.field("cue_shape", (len(SHAPES),))
    b.field(
        "guidance",
        periphery,
        resting_level=p.guidance_resting_level,
        sigmoid=ExpSigmoid(beta=p.guidance_beta),
    )
    for cue, sensor, size, g in (
        ("cue_colour", "periphery.hue", p.hue_samples, p.guidance_colour_gain),
        ("cue_shape", "periphery.shape", len(SHAPES), p.guidance_shape_gain),
    ):
        b.link(
            cue,
            "guidance",
            Projection((2,), (*periphery, size)),
            ComponentMultiply(b.name(sensor)),
            Projection((0, 1, None), periphery, "sum"),
            gain(g),
        )


def add_attention(b: Parts) -> None:
    """FVF at the fovea (boosted by the saccade CoS) and the FVF-gated attended features."""
    p, fovea = b.p, b.fovea
    b.field(
        "fvf",
        fovea,
        kernels=[gauss(p.fvf_excitation, p.fvf_sigma, 2)],
        glob=p.fvf_global_inhibition,
    )
    b.link("fovea.saliency", "fvf", gain(p.fvf_saliency_gain))
    b.link("fovea.centre", "fvf")
    b.link("saccade.cos", "fvf", expand(fovea), gain(p.fvf_boost))
    # the graded attended features: one selective 1-D field each (name, samples, kernel, border)
    for name, samples, excitation, sigma, inhibition, border in (
        ("colour", p.hue_samples, p.colour_excitation, p.colour_sigma,
         p.colour_global_inhibition, "cyclic"),
        ("height", p.height_samples, p.height_excitation, p.height_sigma,
         p.height_global_inhibition, "zero"),
        ("orientation", p.orientation_samples, p.orientation_excitation, p.orientation_sigma,
         p.orientation_global_inhibition, "cyclic"),
    ):  # fmt: skip
        b.field(
            f"attended_{name}",
            (samples,),
            kernels=[gauss(excitation, sigma, 1)],
            glob=inhibition,
            border=border,
        )
    b.field(
        "attended_shape",
        (len(SHAPES),),
        kernels=[GaussKernel(p.shape_self_excitation, sigmas=(0.0,))],
        glob=p.shape_global_inhibition,
    )
    for attended, sensor, size in (
        ("attended_colour", "fovea.hue", p.hue_samples),
        ("attended_shape", "fovea.shape", len(SHAPES)),
        ("attended_height", "fovea.height", p.height_samples),
        ("attended_orientation", "fovea.orientation", p.orientation_samples),
    ):
        b.link(
            "fvf",
            attended,
            Projection((0, 1), (*fovea, size)),
            ComponentMultiply(b.name(sensor)),
            Projection((None, None, 0), (size,), "sum"),
            gain(p.feature_gain),
        )


def add_match(b: Parts) -> None:
    """One match node per feature (attended x cue), the search CoS (all match) and the
    mismatch node (a fixation without a match)."""
    p = b.p
    b.node("match_colour")
    b.node("match_shape")
    b.link(
        "attended_colour",
        "match_colour",
        Convolution([gauss(1.0, p.colour_match_sigma, 1)], border="cyclic"),
        ComponentMultiply(b.name("cue_colour")),
        Projection((None,), (), "sum"),
        gain(p.colour_match_gain),
    )
    b.link(
        "attended_shape",
        "match_shape",
        ComponentMultiply(b.name("cue_shape")),
        Projection((None,), (), "sum"),
        gain(p.shape_match_gain),
    )
    b.node("search_cos", self_excitation=p.search_self_excitation)
    b.link("search", "search_cos", gain(p.search_task_gain))
    b.link("match_colour", "search_cos", gain(p.search_match_gain))
    b.link("match_shape", "search_cos", gain(p.search_match_gain))
    b.node("mismatch", tau=p.mismatch_tau, self_excitation=p.mismatch_self_excitation)
    b.link("saccade.cos", "mismatch", gain(p.mismatch_fixation_gain))
    b.link("search_cos", "mismatch", gain(-p.mismatch_cos_inhibition))
    b.link("mismatch", "search_cos", gain(-p.mismatch_match_inhibition))
