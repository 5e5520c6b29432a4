"""Fixtures of the object tests: a table-and-object MuJoCo model with stiff contact."""

from __future__ import annotations

import mujoco
import pytest

from dexgrasp_env.objects.dropsim import FRICTION, SOLREF, TIMESTEP
from dexgrasp_env.objects.mjcf import add_object


def _table_model(asset, name="object"):
    """A plane at z = 0 and the object, with the stiff contact of the default preset (docs/physics.md)."""
    spec = mujoco.MjSpec()
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1])
    body = add_object(spec, asset, name)
    for geom in spec.geoms:
        geom.condim, geom.friction, geom.solref = 4, list(FRICTION), list(SOLREF)
    return spec, body, spec.compile()


@pytest.fixture
def table_model():
    """``table_model(asset, name) -> (spec, body, model)``."""
    return _table_model
