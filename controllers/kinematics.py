"""Small kinematic solvers on a MuJoCo model (closing a loop, placing a point)."""
import mujoco
import numpy as np


def close_loop(model, data, site_a, site_b, joints, iters=50, tol=1e-6):
    """Move `joints` (names) so that site `site_a` meets site `site_b` (Gauss-Newton on the x-z gap)."""
    a, b = model.site(site_a).id, model.site(site_b).id
    dofs = [model.jnt_dofadr[model.joint(j).id] for j in joints]
    adrs = [model.jnt_qposadr[model.joint(j).id] for j in joints]
    jac_a, jac_b = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for _ in range(iters):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        gap = data.site_xpos[a] - data.site_xpos[b]
        if np.linalg.norm(gap) < tol:
            break
        mujoco.mj_jacSite(model, data, jac_a, None, a)
        mujoco.mj_jacSite(model, data, jac_b, None, b)
        jac = (jac_a - jac_b)[:, dofs]
        step, *_ = np.linalg.lstsq(jac, -gap, rcond=None)
        data.qpos[adrs] += np.clip(step, -0.2, 0.2)
    mujoco.mj_kinematics(model, data)
    return float(np.linalg.norm(data.site_xpos[a] - data.site_xpos[b]))
