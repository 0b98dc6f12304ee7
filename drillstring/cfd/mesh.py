"""blockMesh O-grid of the (eccentric) annulus between the pipe section and the wellbore.

``n_blocks`` blocks with arc edges, ``n_radial`` cells across the gap (two-sided
geometric grading, finest at both walls) and ``n_around`` cells around the annulus.
Four 90° blocks suffice for a concentric gap; an eccentric one needs more: blockMesh
checks each block on its straight-edged corner hex, which turns inside out on the
narrow side unless the outer chord lies outside the inner one,
(b − a)·cos(π/n_blocks) > e. The smallest block count (a multiple of 4 that
divides ``n_around`` into an even number of cells, so a node sits at angle 0) with
a margin of a quarter of the minimum gap is used.
The wellbore is centred at the origin; the cylinder's centre sits at
(x_c, 0), so the narrowest gap is at angle 0, the middle of block 0. The mesh is
one cell deep (``depth`` m): front/back are ``empty`` (2D) or, when an axial
flow is imposed, ``cyclic`` (a z-invariant slab: the axial velocity is solved,
its shear enters the apparent viscosity, and the cost stays 2D).

Patches: ``cylinder`` (the moving pipe wall), ``wellbore`` (fixed), ``front`` and
``back``.

Examples
--------
>>> m = AnnulusMesh(a=0.0635, b=0.1, x_centre=0.0, depth=0.01, level=1)
>>> m.n_cells, m.n_radial, m.n_around, m.n_blocks
(1728, 24, 72, 4)
>>> AnnulusMesh(a=0.0635, b=0.1, x_centre=0.0345, depth=0.01, level=1).n_blocks  # 2 mm gap
12
>>> round(m.first_cell_m * 1e3, 3)                 # mm, wall-normal size of the wall cells
0.166
>>> "arc" in m.block_mesh_dict() and "empty" in m.block_mesh_dict()
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillstring.errors import SimulationError

#: Mesh levels: cells across the gap, cells around. Level 2 is the probe's mesh.
LEVELS = {0: (16, 48), 1: (24, 72), 2: (40, 120), 3: (60, 192)}
#: Ratio of the mid-gap to the wall cell size in each half of the gap.
RADIAL_EXPANSION = 30.0


@dataclass(frozen=True)
class AnnulusMesh:
    """Geometry (m) and resolution of the annulus O-grid.

    ``x_centre`` is the cylinder centre's x (eccentricity plus any initial
    displacement); ``axial`` selects cyclic front/back.
    """

    a: float
    b: float
    x_centre: float
    depth: float
    level: int = 1
    axial: bool = False

    def __post_init__(self) -> None:
        if self.level not in LEVELS:
            raise SimulationError(f"mesh: level={self.level}; choose one of {sorted(LEVELS)}")
        if not self.b - self.a - abs(self.x_centre) > 1e-6:
            raise SimulationError(
                f"mesh: cylinder (r={self.a} m, centre x={self.x_centre} m) touches or cuts the "
                f"wellbore (r={self.b} m); reduce the eccentricity or the initial displacement")
        self.n_blocks  # noqa: B018 - refuses a gap the O-grid cannot block, at construction

    @property
    def n_radial(self) -> int:
        return LEVELS[self.level][0]

    @property
    def n_around(self) -> int:
        return LEVELS[self.level][1]

    @property
    def n_blocks(self) -> int:
        """Blocks around the annulus (see the module docstring)."""
        need = abs(self.x_centre) + 0.25 * self.min_gap_m
        for nb in range(4, self.n_around + 1, 4):
            per_block = self.n_around // nb
            if (self.n_around % nb == 0 and per_block % 2 == 0
                    and (self.b - self.a) * math.cos(math.pi / nb) > need):
                return nb
        raise SimulationError(
            f"mesh: a minimum gap of {self.min_gap_m * 1e3:.3g} mm cannot be blocked at level "
            f"{self.level}; use a higher mesh level or a larger minimum gap")

    @property
    def n_cells(self) -> int:
        return self.n_radial * self.n_around

    @property
    def min_gap_m(self) -> float:
        return self.b - self.a - abs(self.x_centre)

    def _radial_fractions(self) -> np.ndarray:
        """Face positions 0..1 across the gap (blockMesh's two-sided geometric grading)."""
        half = self.n_radial // 2
        r = RADIAL_EXPANSION ** (1.0 / (half - 1))
        sizes = r ** np.arange(half)
        sizes = np.concatenate([sizes, sizes[::-1]])
        return np.concatenate([[0.0], np.cumsum(sizes) / sizes.sum()])

    @property
    def first_cell_m(self) -> float:
        """Wall-normal size of the wall cells at the concentric gap, m."""
        return float(self._radial_fractions()[1] * (self.b - self.a))

    def block_mesh_dict(self) -> str:
        """Body of ``system/blockMeshDict``."""
        a, b, xc, dz = self.a, self.b, self.x_centre, self.depth
        nb = self.n_blocks
        span = 2 * math.pi / nb
        phis = [-span / 2 + span * i for i in range(nb)]
        per_block = self.n_around // nb

        def inner(p: float) -> tuple[float, float]:
            return xc + a * math.cos(p), a * math.sin(p)

        def outer(p: float) -> tuple[float, float]:
            return b * math.cos(p), b * math.sin(p)

        verts = []
        for z in (0.0, dz):
            verts += [(*inner(p), z) for p in phis] + [(*outer(p), z) for p in phis]
        o, up = nb, 2 * nb          # index offsets: outer circle, back plane
        vtext = "\n".join(f"    ({x:.10g} {y:.10g} {z:.10g})  // {i}"
                          for i, (x, y, z) in enumerate(verts))
        half_r = self.n_radial // 2
        grading = (f"((0.5 0.5 {RADIAL_EXPANSION:g}) (0.5 0.5 {1 / RADIAL_EXPANSION:.10g})) 1 1")
        blocks, edges = [], []
        faces: dict[str, list[str]] = {"cylinder": [], "wellbore": [], "front": [], "back": []}
        for i in range(nb):
            j = (i + 1) % nb
            blocks.append(f"    hex ({i} {o + i} {o + j} {j} {up + i} {up + o + i} {up + o + j} "
                          f"{up + j}) ({self.n_radial} {per_block} 1) simpleGrading ({grading})")
            mid = phis[i] + span / 2
            for off, (x, y) in ((0, inner(mid)), (o, outer(mid))):
                for zoff, z in ((0, 0.0), (up, dz)):
                    edges.append(f"    arc {i + off + zoff} {j + off + zoff} "
                                 f"({x:.10g} {y:.10g} {z:.10g})")
            faces["cylinder"].append(f"({i} {up + i} {up + j} {j})")
            faces["wellbore"].append(f"({o + i} {o + j} {up + o + j} {up + o + i})")
            faces["front"].append(f"({i} {j} {o + j} {o + i})")
            faces["back"].append(f"({up + i} {up + o + i} {up + o + j} {up + j})")
        assert 2 * half_r == self.n_radial

        def patch(name: str, kind: str, extra: str = "") -> str:
            fl = "\n".join(f"            {f}" for f in faces[name])
            return (f"    {name}\n    {{\n        type {kind};\n{extra}"
                    f"        faces\n        (\n{fl}\n        );\n    }}")

        if self.axial:
            ends = [patch("front", "cyclic", "        neighbourPatch back;\n"),
                    patch("back", "cyclic", "        neighbourPatch front;\n")]
        else:
            ends = [patch("front", "empty"), patch("back", "empty")]
        bnd = "\n".join([patch("cylinder", "wall"), patch("wellbore", "wall"), *ends])
        return (
            "scale 1;\n\nvertices\n(\n" + vtext + "\n);\n\nblocks\n(\n" + "\n".join(blocks)
            + "\n);\n\nedges\n(\n" + "\n".join(edges) + "\n);\n\nboundary\n(\n" + bnd
            + "\n);\n\nmergePatchPairs\n(\n);\n")

    def cell_geometry(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Approximate (ξ, local gap h (m), area (m²)) of every cell in blockMesh's order.

        ξ ∈ (0, 1) is the fractional position across the gap at the cell centre.
        blockMesh numbers cells block by block, radial index fastest, then
        circumferential. Points are interpolated between the two arcs as blockMesh
        does for these blocks (exact on the arcs, linear in between); used only to
        initialise the axial velocity.
        """
        frac = self._radial_fractions()
        xi = 0.5 * (frac[1:] + frac[:-1])
        dxi = np.diff(frac)
        nb = self.n_blocks
        per_block = self.n_around // nb
        dphi = 2 * math.pi / self.n_around
        xis, hs, areas = [], [], []
        for i in range(nb):
            phi = -math.pi / nb + 2 * math.pi * i / nb + (np.arange(per_block) + 0.5) * dphi
            pin = np.stack([self.x_centre + self.a * np.cos(phi), self.a * np.sin(phi)], axis=1)
            pout = np.stack([self.b * np.cos(phi), self.b * np.sin(phi)], axis=1)
            h = np.linalg.norm(pout - pin, axis=1)
            # radius of the cell centre about the wellbore centre: arc length element
            for jc in range(per_block):
                rmid = np.linalg.norm(pin[jc][None, :] * (1 - xi[:, None]) + pout[jc][None, :]
                                      * xi[:, None], axis=1)
                xis.append(xi)
                hs.append(np.full_like(xi, h[jc]))
                areas.append(dxi * h[jc] * rmid * dphi)
        return np.concatenate(xis), np.concatenate(hs), np.concatenate(areas)

    def axial_velocity(self, mean_m_s: float) -> np.ndarray:
        """Initial axial velocity per cell (m/s) with area-weighted mean ``mean_m_s``.

        Laminar slot flow across the local gap, 6ξ(1 − ξ), scaled by h² so the
        wider side carries more flow (the narrow-gap limit of the eccentric
        annulus); exact in shape for a narrow concentric gap, a starting field
        otherwise — the ``meanVelocityForce`` source and the momentum equation
        develop it.
        """
        xi, h, area = self.cell_geometry()
        w = 6.0 * xi * (1.0 - xi) * h**2
        return w * (mean_m_s / (np.sum(w * area) / np.sum(area)))
