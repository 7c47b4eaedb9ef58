"""OpenFOAM v1912 case dictionaries for the stepped-roof precursor (Table 2 of
Zhao et al. 2016; docs/design.md §3): inlet profiles, boundary conditions,
simpleFoam schemes and solver controls."""

from __future__ import annotations

import os

import numpy as np

from polymesh import header

C_MU = 0.09  # Table 2


def inlet_profiles(z, v_b, z_b, alpha):
    """u, k, epsilon at heights z (m), Table 2.

    u = v_b (z/z_b)^alpha; I_u = 0.23 (z < 5 m), 0.1 (z/350)^-0.21 (5 <= z <= 350 m);
    k = 1.5 (u I_u)^2; eps = C_mu^0.75 k^1.5 / L, L = 100 (z/30)^0.5.
    """
    z = np.asarray(z, float)
    u = v_b * (z / z_b) ** alpha
    i_u = np.where(z < 5.0, 0.23, 0.1 * (np.clip(z, 5.0, 350.0) / 350.0) ** -0.21)
    k = 1.5 * (u * i_u) ** 2
    length = 100.0 * (z / 30.0) ** 0.5
    eps = C_MU**0.75 * k**1.5 / length
    return u, k, eps


def _list_scalar(a):
    return f"nonuniform List<scalar>\n{len(a)}\n(\n" + "".join(f"{v:.10g}\n" for v in a) + ")"


def _list_vector(u):
    return f"nonuniform List<vector>\n{len(u)}\n(\n" + "".join(f"({v:.10g} 0 0)\n" for v in u) + ")"


def _field(case, name, cls, dims, internal, patches):
    body = "".join(
        f"    {p}\n    {{\n" + "".join(f"        {k:<15} {v};\n" for k, v in bc.items()) + "    }\n"
        for p, bc in patches.items()
    )
    with open(os.path.join(case, "0", name), "w") as f:
        f.write(header(cls, "0", name))
        f.write(f"dimensions      {dims};\n\ninternalField   {internal};\n\nboundaryField\n{{\n{body}}}\n")


def write_fields(case, mesh, prm):
    """0/U, p, k, epsilon, omega, nut.  The internal field starts from the inlet profile
    at each cell's height (zero in no cell: the walls get there by themselves)."""
    os.makedirs(os.path.join(case, "0"), exist_ok=True)
    v_b, z_b, alpha = prm["v_b"], prm["z_b"], prm["alpha"]
    z_in = mesh.patch_centres["inlet"][:, 1]
    u_in, k_in, e_in = inlet_profiles(z_in, v_b, z_b, alpha)
    zc_cells = np.repeat(mesh.zc, mesh.nx).reshape(mesh.nz, mesh.nx)[~mesh.solid]
    u_c, k_c, e_c = inlet_profiles(zc_cells, v_b, z_b, alpha)
    sym = {"type": "symmetry"}
    emp = {"type": "empty"}
    _field(
        case,
        "U",
        "volVectorField",
        "[0 1 -1 0 0 0 0]",
        _list_vector(u_c),
        {
            "inlet": {"type": "fixedValue", "value": _list_vector(u_in)},
            "outlet": {"type": "zeroGradient"},
            "ground": {"type": "noSlip"},
            "building": {"type": "noSlip"},
            "top": sym,
            "frontAndBack": emp,
        },
    )
    _field(
        case,
        "p",
        "volScalarField",
        "[0 2 -2 0 0 0 0]",
        "uniform 0",
        {
            "inlet": {"type": "zeroGradient"},
            "outlet": {"type": "fixedValue", "value": "uniform 0"},
            "ground": {"type": "zeroGradient"},
            "building": {"type": "zeroGradient"},
            "top": sym,
            "frontAndBack": emp,
        },
    )
    for name, dims, inl, cells, wall in (
        ("k", "[0 2 -2 0 0 0 0]", k_in, k_c, "kqRWallFunction"),
        ("epsilon", "[0 2 -3 0 0 0 0]", e_in, e_c, "epsilonWallFunction"),
    ):
        _field(
            case,
            name,
            "volScalarField",
            dims,
            _list_scalar(cells),
            {
                "inlet": {"type": "fixedValue", "value": _list_scalar(inl)},
                "outlet": {"type": "zeroGradient"},
                "ground": {"type": wall, "value": "uniform %.6g" % float(np.median(cells))},
                "building": {"type": wall, "value": "uniform %.6g" % float(np.median(cells))},
                "top": sym,
                "frontAndBack": emp,
            },
        )
    # omega for the k-omega family (unused by the k-epsilon models): omega = eps / (C_mu k)
    _field(
        case,
        "omega",
        "volScalarField",
        "[0 0 -1 0 0 0 0]",
        _list_scalar(e_c / (C_MU * k_c)),
        {
            "inlet": {"type": "fixedValue", "value": _list_scalar(e_in / (C_MU * k_in))},
            "outlet": {"type": "zeroGradient"},
            "ground": {"type": "omegaWallFunction", "value": "uniform 1"},
            "building": {"type": "omegaWallFunction", "value": "uniform 1"},
            "top": sym,
            "frontAndBack": emp,
        },
    )
    _field(
        case,
        "nut",
        "volScalarField",
        "[0 2 -1 0 0 0 0]",
        "uniform 0",
        {
            "inlet": {"type": "calculated", "value": "uniform 0"},
            "outlet": {"type": "calculated", "value": "uniform 0"},
            "ground": {"type": "nutkWallFunction", "value": "uniform 0"},
            "building": {"type": "nutkWallFunction", "value": "uniform 0"},
            "top": sym,
            "frontAndBack": emp,
        },
    )


def write_constant(case, prm):
    d = os.path.join(case, "constant")
    os.makedirs(d, exist_ok=True)
    nu = prm["mu"] / prm["rho"]
    with open(os.path.join(d, "transportProperties"), "w") as f:
        f.write(header("dictionary", "constant", "transportProperties"))
        f.write(f"transportModel  Newtonian;\n\nnu              {nu:.8g};\n")
    with open(os.path.join(d, "turbulenceProperties"), "w") as f:
        f.write(header("dictionary", "constant", "turbulenceProperties"))
        f.write(
            "simulationType  RAS;\n\nRAS\n{\n"
            f"    RASModel        {prm['turbulence']};\n    turbulence      on;\n    printCoeffs     on;\n"
            "}\n"
        )


def monitor_functions(mon, rho):
    """Per-iteration monitors for the steady criterion of issue 4: the force on the building
    patch (forces, rhoInf = rho; the mesh is one span thick, so divide by span for N/m) and the
    velocity at probes on the line z = 1.05 H over the lower roof (cell values)."""
    x0, h, x1, y = mon["x_windward_m"], mon["H_m"], mon["x_step_m"], mon["y_m"]
    n = int(mon.get("probes", 61))
    # end points 0.1 mm inside the walls so that every probe finds its cell
    a, b = x0 + 1e-4, x1 - 1e-4
    pts = "".join(f"            ({a + (b - a) * j / (n - 1):.6f} {y:.6f} {1.05 * h:.6f})\n" for j in range(n))
    return f"""
functions
{{
    forces
    {{
        type            forces;
        libs            ("libforces.so");
        writeControl    timeStep;
        writeInterval   1;
        patches         (building);
        rho             rhoInf;
        rhoInf          {rho};
        CofR            (0 0 0);
        log             false;
    }}
    roofLine
    {{
        type            probes;
        libs            ("libsampling.so");
        writeControl    timeStep;
        writeInterval   1;
        fields          (U);
        probeLocations
        (
{pts}        );
    }}
}}
"""


def write_system(case, prm):
    d = os.path.join(case, "system")
    os.makedirs(d, exist_ok=True)
    n = int(prm["iterations"])
    tol = float(prm.get("residual_tol", 1e-5))
    # intermediate writes for inspection; a divisor of n so the last iteration is written
    write_every = next(d for d in range(min(n, 500), 0, -1) if n % d == 0)
    with open(os.path.join(d, "controlDict"), "w") as f:
        f.write(header("dictionary", "system", "controlDict"))
        f.write(
            f"""application     simpleFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         {n};
deltaT          1;
writeControl    timeStep;
writeInterval   {write_every};
purgeWrite      2;
writeFormat     ascii;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
"""
        )
        mon = prm.get("monitor")
        if mon:
            f.write(monitor_functions(mon, prm["rho"]))
    with open(os.path.join(d, "fvSchemes"), "w") as f:
        f.write(header("dictionary", "system", "fvSchemes"))
        f.write(
            """ddtSchemes { default steadyState; }
gradSchemes
{
    default         Gauss linear;
    grad(U)         cellLimited Gauss linear 1;
}
divSchemes
{
    default         none;
    div(phi,U)      bounded Gauss linearUpwind grad(U);
    div(phi,k)      bounded Gauss limitedLinear 1;
    div(phi,epsilon) bounded Gauss limitedLinear 1;
    div(phi,omega)  bounded Gauss limitedLinear 1;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
wallDist { method meshWave; }
"""
        )
    with open(os.path.join(d, "fvSolution"), "w") as f:
        f.write(header("dictionary", "system", "fvSolution"))
        f.write(
            f"""solvers
{{
    p
    {{
        solver          GAMG;
        smoother        GaussSeidel;
        tolerance       1e-08;
        relTol          0.05;
    }}
    "(U|k|epsilon|omega)"
    {{
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-09;
        relTol          0.1;
    }}
}}
SIMPLE
{{
    nNonOrthogonalCorrectors 0;
    consistent      yes;
    residualControl
    {{
        p               {tol};
        U               {tol};
        "(k|epsilon|omega)" {tol};
    }}
}}
relaxationFactors
{{
    equations
    {{
        U               0.7;
        ".*"            0.7;
    }}
}}
"""
        )
