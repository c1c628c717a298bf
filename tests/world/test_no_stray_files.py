"""Nothing the world runs writes into the user's current directory uninvited."""

from __future__ import annotations

import logging

import numpy as np

import intentio.world  # noqa: F401  (chooses the GL backend, installs the warning handler)


def test_mujoco_warnings_are_logged_not_written_to_the_current_directory(
    tmp_path, monkeypatch, caplog
):
    import mujoco  # after intentio.world, which must choose MUJOCO_GL first

    monkeypatch.chdir(tmp_path)
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><freejoint/><geom size=".1"/></body></worldbody></mujoco>'
    )
    data = mujoco.MjData(model)
    data.qvel[:] = np.nan  # an unstable simulation: MuJoCo warns
    with caplog.at_level(logging.WARNING, logger="intentio.world.mujoco"):
        mujoco.mj_step(model, data)
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number == 1
    assert any("QVEL" in r.getMessage() for r in caplog.records)
    assert list(tmp_path.iterdir()) == []
