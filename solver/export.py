"""CSV text of gauge histories and profiles, shared by the CLI and the app."""

import io

import numpy as np


def material_labels(config, body):
    """Per particle: the body's material name, or 'projectile' / 'layer k'."""
    names = [config.projectile.name or "projectile"]
    names += [layer.name or f"layer {k}" for k, layer in enumerate(config.layers, 1)]
    return [names[b] for b in body]


def gauges_csv(t, gauges, names):
    """Header ``t,A,B,C,...`` then one row per sample."""
    buf = io.StringIO()
    np.savetxt(buf, np.column_stack([t, gauges]), delimiter=",",
               header=",".join(("t",) + tuple(names)), comments="", fmt="%.10g")
    return buf.getvalue()


def profiles_csv(frame, labels):
    """Header ``x,rho,p,u,h,material`` then one row per particle of ``frame``."""
    rows = ["x,rho,p,u,h,material"]
    for k in range(frame.x.shape[0]):
        rows.append(f"{frame.x[k]:.10g},{frame.rho[k]:.10g},{frame.p[k]:.10g},"
                    f"{frame.u[k]:.10g},{frame.h[k]:.10g},{labels[k]}")
    return "\n".join(rows) + "\n"
