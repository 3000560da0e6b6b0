"""Gain tables: shipped, reproducible from their spec, and doing what the tuning promised."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest

from animator.character.character import character_ids
from animator.character.skeleton import load_skeleton
from animator.sim.characters import CharacterSim
from animator.sim.errors import GainTableError
from animator.sim.gain_spec import load_spec, parse_spec
from animator.sim.gain_table import load_gain_table, parse_table
from animator.sim.inertia_weighting import inertia_weighted_table, reference_pose_rad
from gesture_tools.sim.tuning import measure_overshoot_deg, prototype_movement, tune_dof


def _prototype_overshoot(sim: CharacterSim, name: str) -> float:
    spec = load_spec()
    skeleton = sim.model.skeleton
    dof = skeleton.dof_index(name)
    prototype = prototype_movement(skeleton, spec, dof, np.random.default_rng([spec.seed, dof]))
    return measure_overshoot_deg(
        sim.model, sim.gains, prototype, reference_pose_rad(skeleton, spec)
    )


@pytest.mark.parametrize("character", character_ids())
def test_every_character_ships_a_valid_mirror_symmetric_table(character: str) -> None:
    skeleton = load_skeleton()
    table = load_gain_table(character, skeleton)
    assert table.character == character
    assert "seed" in table.provenance and "command" in table.provenance
    for i, name in enumerate(table.dof_names):
        if name.startswith("right"):
            j = table.dof_names.index("left" + name[len("right") :])
            assert table.stiffness_nm[i] == table.stiffness_nm[j]
            assert table.damping_nms[i] == table.damping_nms[j]
    assert np.all(table.stiffness_nm > 0) and np.all(table.damping_nms > 0)
    # the table was computed from the spec as it stands (re-run the tuning after editing it)
    assert table.spec == load_spec()


def test_the_shipped_stiffness_is_the_inertia_weighted_first_guess(sim: CharacterSim) -> None:
    """kp = max(ω₀² I, margin · M g d⊥), recomputed from the model: matches the file."""
    skeleton = sim.model.skeleton
    spec = load_spec()
    fresh = inertia_weighted_table("default", skeleton, spec, {})
    np.testing.assert_allclose(fresh.stiffness_nm, sim.gains.stiffness_nm, rtol=1e-5)
    np.testing.assert_allclose(fresh.effective_inertia_kg_m2, sim.gains.effective_inertia_kg_m2,
                               rtol=1e-5)  # fmt: skip
    omega = np.array([spec.part_of(d.joint).natural_frequency_rad_s for d in skeleton.dofs])
    ratio = fresh.stiffness_nm / (omega**2 * fresh.effective_inertia_kg_m2)
    assert np.all(ratio >= 1.0 - 1e-12)  # inertia weighting, raised only by the gravity floor
    assert np.mean(np.isclose(ratio, 1.0)) > 0.9


@pytest.mark.parametrize("name", ["head.axial", "leftIndexDistal.flexion"])
def test_the_recorded_overshoot_reproduces(sim: CharacterSim, name: str) -> None:
    i = sim.model.skeleton.dof_index(name)
    assert _prototype_overshoot(sim, name) == pytest.approx(sim.gains.overshoot_deg[i], abs=0.01)


def test_retuning_a_dof_against_the_shipped_table_finds_its_damping(sim: CharacterSim) -> None:
    spec = load_spec()
    dof = sim.model.skeleton.dof_index("head.axial")
    result = tune_dof(sim.model, sim.gains, spec, dof, spec.seed)
    assert result.damping_ratio == pytest.approx(sim.gains.damping_ratio[dof], abs=0.03)
    assert result.overshoot_deg == pytest.approx(spec.part_of("head").overshoot_deg, abs=0.1)


def test_the_elbow_overshoots_its_target_with_the_shipped_gains(sim: CharacterSim) -> None:
    """§6.6: 'a two-degree overshoot in elbow angle at the end of the transition'; the spec's
    elbow target is 1.5° on NOVA's median elbow stroke (README "Kinematic and dynamic")."""
    target = load_spec().part_of("leftLowerArm").overshoot_deg
    assert 1.0 <= target <= 3.0
    assert _prototype_overshoot(sim, "leftLowerArm.flexion") == pytest.approx(target, abs=0.25)
    assert _prototype_overshoot(sim, "rightLowerArm.flexion") == pytest.approx(target, abs=0.25)


def _spec_document() -> dict[str, object]:
    text = resources.files("animator").joinpath("data/gains/spec.json").read_text("utf-8")
    document: dict[str, object] = json.loads(text)
    return document


def test_a_malformed_spec_is_rejected_naming_the_file_and_field() -> None:
    raw = _spec_document()
    raw["parts"][4]["natural_frequency_rad_s"] = -3.0  # type: ignore[index]
    with pytest.raises(GainTableError, match=r"spec\.json: parts\.4\.natural_frequency_rad_s"):
        parse_spec(json.dumps(raw))
    raw = _spec_document()
    del raw["seed"]
    with pytest.raises(GainTableError, match=r"spec\.json: seed: Field required"):
        parse_spec(json.dumps(raw))
    raw = _spec_document()
    raw["relaxed_arm"]["blend_seconds"] = 0.2  # type: ignore[index]
    with pytest.raises(GainTableError, match=r"relaxed_arm\.blend_seconds: Extra inputs"):
        parse_spec(json.dumps(raw))


def test_a_string_for_a_boolean_is_an_error_not_true() -> None:
    """Issue 11: '"tune": "false"' used to count as true; it names the file and the field."""
    raw = _spec_document()
    raw["parts"][0]["tune"] = "false"  # type: ignore[index]
    with pytest.raises(GainTableError, match=r"spec\.json: parts\.0\.tune: Input should be a "
                       r"valid boolean \(got 'false'\)"):  # fmt: skip
        parse_spec(json.dumps(raw))
    table = json.loads(
        resources.files("animator").joinpath("data/gains/jl.json").read_text("utf-8")
    )
    table["dofs"][3]["tuned"] = "false"
    with pytest.raises(GainTableError, match=r"data/gains/jl\.json: dofs\.3\.tuned"):
        parse_table(json.dumps(table), load_skeleton(), "data/gains/jl.json")


def test_a_table_for_another_skeleton_is_rejected() -> None:
    skeleton = load_skeleton()
    doc = json.loads(
        resources.files("animator").joinpath("data/gains/default.json").read_text("utf-8")
    )
    doc["dofs"] = doc["dofs"][:-1]
    with pytest.raises(GainTableError, match=r"missing: \['rightFoot.inversion'\]"):
        parse_table(json.dumps(doc), skeleton, "data/gains/default.json")
    with pytest.raises(GainTableError, match="no gain table for character 'zz'"):
        load_gain_table("zz", skeleton)


def test_the_earlier_stiff_tables_stay_available_as_the_tracking_set() -> None:
    """The default tables run at the low working tension (kp halved against the earlier
    tracking tables in the spine, head and arms); the tracking tables ship unchanged, with the
    spec that made them."""
    skeleton = load_skeleton()
    tuned = load_gain_table("jl", skeleton)
    tracking = load_gain_table("jl", skeleton, "tracking")
    assert tracking.spec != tuned.spec
    spec_text = resources.files("animator").joinpath("data/gains/tracking/spec.json")
    assert tracking.spec == parse_spec(spec_text.read_text("utf-8"))
    arms = np.isin(np.array(tuned.parts), ["shoulder", "elbow", "wrist", "clavicle"])
    ratio = tuned.stiffness_nm[arms] / tracking.stiffness_nm[arms]
    # ω₀ scaled by 1/√2 (gravity's floor lifts a few DOFs a little above half)
    assert np.median(ratio) == pytest.approx(0.5, abs=0.01)
    assert np.all(ratio < 0.75)
    with pytest.raises(GainTableError, match="unknown gain set 'soft'; valid: tuned, tracking"):
        load_gain_table("jl", skeleton, "soft")  # type: ignore[arg-type]
