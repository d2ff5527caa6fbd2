"""Validation cases of what is kept or at rest, for validate.py: a rigid body
and a ball of liquid spinning in zero gravity (angular momentum), heat
conduction in a bar and from a sphere (erf solutions), and an immiscible drop
at rest."""
import math
import os

import numpy as np

from case_base import Case, frame_particles, read_csv


class Spin(Case):
    name = "spin"
    title = "A rigid body spinning in zero gravity"
    reference = "conservation: angular momentum and kinetic energy kept"
    quantity = ("|L / L_0 - 1| after one turn (rigid, rigid-fluid constraint; the defaults: "
                "APIC, the scene having a body; the other constraints, modes and FLIP below)")
    resolutions = [32, 64]
    threshold = 0.02
    turns = 5
    note = ("The linear and quadratic bodies deform halfway (beta 0.5). With APIC (the default "
            "transfer `auto` takes it in a scene with bodies), "
            "the particles carry the body's motion to the grid and back; a rigid body's particles "
            "then move with its matched motion, a soft body's by Eq. 16 in the frame that turns "
            "with it (the body's velocity and spin kept whole, the rest averaged; what the body's "
            "stretching would add to its angular momentum taken off as a spin). With FLIP and "
            "the paper's Eq. 16, measured stage by stage on the 32-cell box (rigid): about 2 % of "
            "L per step goes in shape matching (Eq. 16 averages the particle's velocity with its "
            "move to the goal, so the velocity turns by a quarter of the body's turn) and 0.4-1 % "
            "per step in g2p (the grid's velocity near the body's faces, extrapolated into the "
            "empty cells around it, differs from what the particles gave it); the rigid-fluid "
            "constraint sets the velocity to the body's rigid motion from its momentum and loses "
            "only the g2p share.")

    def h(self, n):
        return 1.0 / n

    def scene(self, n, variant=("rigid", "rigid_fluid")):
        mode, constraint = variant[:2]
        transfer = ["flip: {transfer: %s}" % variant[2]] if len(variant) > 2 else []
        return "\n".join([
            "# A box 0.4 x 0.3 x 0.2 m turning once a second about z, nothing else in the tank.",
            "domain: {size: [1, 1, 1], cell_size: %.17g}" % self.h(n),
            "gravity: [0, 0, 0]",
            "materials: {steel: {density: 2000, mode: %s, alpha: 1.0, beta: 0.5, constraint: %s}}"
            % (mode, constraint),
            "bodies: [{shape: box, material: steel, min: [0.3, 0.35, 0.4], max: [0.7, 0.65, 0.6],",
            "          spin: [0, 0, %.17g]}]" % (2 * math.pi)] + transfer +
            ["time: {frames: %d, fps: 20}" % (20 * self.turns)]) + "\n"

    def variants(self):
        # The defaults (APIC) with each constraint and mode, then FLIP with each.
        return [("rigid", "shape_matching"), ("rigid", "macklin"), ("linear", "shape_matching"),
                ("quadratic", "shape_matching"), ("rigid", "rigid_fluid", "flip"),
                ("rigid", "shape_matching", "flip"), ("rigid", "macklin", "flip"),
                ("linear", "shape_matching", "flip"), ("quadratic", "shape_matching", "flip")]

    def analyse(self, out, n):
        b = read_csv(os.path.join(out, "bodies.csv"))
        t = b["time"]
        L = np.sqrt(b["lx"] ** 2 + b["ly"] ** 2 + b["lz"] ** 2)
        E = b["kinetic_energy"]
        # the state before the first step: the seeded spin, w about the centre
        one = np.argmin(np.abs(t - 1.0))
        return dict(value=L[one] / L[0], reference=1.0, error=abs(L[one] / L[0] - 1), t=t, L=L / L[0],
                    E=E / E[0], extra="after %d turns L %.3f, E %.3f of the first step's"
                    % (self.turns, L[-1] / L[0], E[-1] / E[0]))

    def plot(self, ax, runs):
        for k, (n, r) in enumerate(runs):
            c = "C%d" % k  # one colour per grid: L solid, E dotted
            ax.plot(r["t"], r["L"], color=c, label="angular momentum, %d cells" % n, lw=1)
            ax.plot(r["t"], r["E"], color=c, ls=":", label="kinetic energy, %d cells" % n, lw=1)
        ax.axhline(1.0, color="k", ls="--", lw=1)
        ax.set_xlabel("time [s] (one turn per second)")
        ax.set_ylabel("over the first step's value")


class LiquidSpin(Case):
    name = "liquid_spin"
    title = "A ball of liquid turning in zero gravity"
    reference = "conservation: nothing acts on it, so its angular momentum is kept"
    quantity = ("|L / L_0 - 1| after one turn, L about the particles' centre of mass "
                "(the defaults' FLIP, the scene having no bodies; APIC below)")
    resolutions = [64, 128]  # cells per 2 m: 6.4 and 12.8 across the ball's radius
    threshold = 0.05
    radius, turns = 0.2, 1
    note = ("A ball of water of radius 0.2 m turning once a second about y in the middle of a "
            "3 x 1 x 3 m box, alone. Without surface tension the spin flattens it (its poles "
            "fall in, its equator flies out) into a disc under 2 cells thick by 0.5 s at 64 "
            "cells, which reaches 1.0-1.15 m from the axis in the turn, short of the walls (a 2 m "
            "box's were reached at 0.9 s). Where it went, stage by stage (the particles' L with "
            "APIC's affine part, which the frames read here do not carry), and what keeps it "
            "now: away from the walls the free liquid moves straight by the new velocity g2p "
            "read (x + dt u, APIC's own, FLIP's the grid's at the particle; it leaves x x u as "
            "it was, where RK2's midpoint took 12.9 / 12.4 % of L over the turn at 64 cells "
            "with APIC / FLIP); FLIP's increment beside the surface is the increment "
            "extrapolated (flip.consistent_increment); the density projection turns each "
            "shifted particle's velocity with its shift (keeping it, x x v changed by d x v). "
            "With FLIP moved by its own velocity, as first tried: 7.4 % at 64 cells without the "
            "consistent increment, 1.9 % more without the shift's turn. What the defaults' "
            "FLIP still loses is mostly its blend with PIC (flip.ratio 0.95: with 1 the ball "
            "kept 0.996 of L at 64 cells, but 0.99 put the 16-cell dam break's front 20.8 % "
            "off Ritter; FLIP with APIC's affine splat lost 1.8 %, but put the sloshing wave "
            "2.0 % off at 32 cells and Ritter's front 25.3 % at 16); "
            "APIC, which has no blend, loses the extrapolation's overwrite of the air faces "
            "beside the surface. APIC for every scene puts the sloshing wave at 32 cells and "
            "the coarse dam breaks further from theory (runs/bench/NOTES.md, 2026-12-25).")

    def h(self, n):
        return 2.0 / n

    def scene(self, n, variant=()):
        transfer = ["flip: {transfer: %s}" % variant[0]] if variant else []
        return "\n".join([
            "# A ball of water turning once a second about y, alone: the disc it flings",
            "# itself into reaches 1.0-1.15 m from the axis in one turn, short of the walls.",
            "domain: {size: [3, 1, 3], cell_size: %.17g}" % self.h(n),
            "gravity: [0, 0, 0]",
            "materials: {water: {density: 1000}}",
            "fluids: [{shape: sphere, material: water, center: [1.5, 0.5, 1.5], radius: %g," % self.radius,
            "          spin: [0, %.17g, 0]}]" % (2 * math.pi)] + transfer +
            ["time: {frames: %d, fps: 10}" % (10 * self.turns)]) + "\n"

    def variants(self):
        return [("apic",)]

    def analyse(self, out, n):
        t, L = [], []
        for time, (x, v) in frame_particles(out, "position", "velocity"):
            x, v = x.astype(float), v.astype(float)
            t.append(time)
            L.append(np.cross(x - x.mean(axis=0), v).sum(axis=0)[1])  # one material: mass cancels
        t, L = np.array(t), np.array(L) / L[0]
        return dict(value=L[-1], reference=1.0, error=abs(L[-1] - 1), t=t, L=L,
                    extra="L after %.1f s %.3f of the start's" % (t[-1], L[-1]))

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["t"], r["L"], label="%d cells (FLIP)" % n, lw=1)
        ax.axhline(1.0, color="k", ls="--", lw=1)
        ax.set_xlabel("time [s] (one turn per second)")
        ax.set_ylabel("angular momentum over the start's")


class HeatSlab(Case):
    name = "heat_slab"
    title = "Heat: 1-D conduction between two half-spaces"
    reference = "T = (T1 + T0)/2 + (T1 - T0)/2 erf((x0 - x) / (2 sqrt(kappa t)))"
    quantity = "largest |T - T_exact| along the bar over T1 - T0"
    resolutions = [16, 32, 64]
    threshold = 0.08
    kappa, t_end = 1e-3, 10.0

    note = ("A bar 4 cells across, left half at 1, right half at 0, insulated; the grid "
            "temperature along its axis at t = 10 s from a line of probes.")
    def h(self, n):
        return 1.0 / n

    def scene(self, n):
        h = self.h(n)
        return "\n".join([
            "# A bar along x, left half at 1, right half at 0, at rest in zero gravity.",
            "domain: {size: [1, %.17g, %.17g], cell_size: %.17g}" % (4 * h, 4 * h, h),
            "gravity: [0, 0, 0]",
            "materials: {rod: {density: 1000, diffusivity: %g}}" % self.kappa,
            "fluids:",
            "  - {shape: box, material: rod, min: [0, 0, 0], max: [0.5, 1, 1], temperature: 1}",
            "  - {shape: box, material: rod, min: [0, 0, 0], max: [1, 1, 1], temperature: 0}",
            "time: {frames: 10, fps: 1, max_dt: 0.05}",
            "heat: {solver: {rtol: 1.0e-10}}",
            "probes: [{name: bar, from: [%.17g, %.17g, %.17g], to: [%.17g, %.17g, %.17g], count: %d}]"
            % (h / 2, 2 * h, 2 * h, 1 - h / 2, 2 * h, 2 * h, n)]) + "\n"

    def exact(self, x, t):
        return 0.5 * np.array([math.erfc((xi - 0.5) / (2 * math.sqrt(self.kappa * t))) for xi in x])

    def analyse(self, out, n):
        h = self.h(n)
        p = read_csv(os.path.join(out, "probes.csv"))
        t = p["time"][-1]
        T = np.array([p["bar_%d_temperature" % c][-1] for c in range(n)])
        x = (np.arange(n) + 0.5) * h
        err = np.max(np.abs(T - self.exact(x, t)))
        return dict(value=err, reference=0.0, error=err, x=x, T=T, t_end=t, extra="")

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["x"], r["T"], ".", ms=3, label="%d cells" % n)
        x = np.linspace(0, 1, 400)
        ax.plot(x, self.exact(x, runs[-1][1]["t_end"]), "k--", lw=1, label="erf solution")
        ax.set_xlim(0.25, 0.75)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("temperature at t = %g s" % runs[-1][1]["t_end"])


class HeatSphere(Case):
    name = "heat_sphere"
    title = "Heat: a hot sphere cooling in a still liquid (3-D)"
    reference = ("a sphere at T1 in an unbounded medium at T0: (T - T0)/(T1 - T0) = (erf((a-r)/s) + "
                 "erf((a+r)/s))/2 - s/(2 sqrt(pi) r) (exp(-(a-r)^2/s^2) - exp(-(a+r)^2/s^2)), s = 2 sqrt(kappa t)")
    quantity = "largest |T - T_exact| along a radius over T1 - T0"
    resolutions = [12, 24, 36]  # cells along the 0.6 m box
    threshold = 0.15
    kappa, R, t_end, size = 1e-3, 0.1, 2.0, 0.6

    note = ("A sphere of radius 0.1 m at 1 in a 0.6 m box at 0, zero gravity; at 2 s the walls "
            "lie 4.5 sqrt(kappa t) beyond the sphere's surface, so the unbounded solution "
            "holds there. Read along a radius by probes at the cells' centres.")
    def h(self, n):
        return self.size / n

    def scene(self, n):
        h, c = self.h(n), self.size / 2
        return "\n".join([
            "# A sphere at 1 in a closed box of the same liquid at 0, zero gravity.",
            "domain: {size: [%g, %g, %g], cell_size: %.17g}" % (self.size, self.size, self.size, h),
            "gravity: [0, 0, 0]",
            "materials: {oil: {density: 900, diffusivity: %g}}" % self.kappa,
            "fluids:",
            "  - {shape: sphere, material: oil, center: [%g, %g, %g], radius: %g, temperature: 1}"
            % (c, c, c, self.R),
            "  - {shape: box, material: oil, min: [0, 0, 0], max: [%g, %g, %g], temperature: 0}"
            % (self.size, self.size, self.size),
            "time: {frames: %d, fps: 5, max_dt: 0.05}" % round(self.t_end * 5),
            "heat: {solver: {rtol: 1.0e-10}}",
            "probes: [{name: r, from: [%.17g, %.17g, %.17g], to: [%.17g, %.17g, %.17g], count: %d}]"
            % (c + h / 2, c + h / 2, c + h / 2, self.size - h / 2, c + h / 2, c + h / 2, n // 2)]) + "\n"

    def exact(self, r, t):
        s = 2 * math.sqrt(self.kappa * t)
        R = self.R
        out = []
        for ri in np.atleast_1d(r):
            v = 0.5 * (math.erf((R - ri) / s) + math.erf((R + ri) / s)) - \
                (s / (2 * math.sqrt(math.pi)) / ri) * (math.exp(-((R - ri) / s) ** 2) - math.exp(-((R + ri) / s) ** 2))
            out.append(v)
        return np.array(out)

    def analyse(self, out, n):
        h, c = self.h(n), self.size / 2
        p = read_csv(os.path.join(out, "probes.csv"))
        t = p["time"][-1]
        count = n // 2
        pts = [(c + h / 2 + k * (self.size / 2 - h) / (count - 1)) for k in range(count)]
        # each probe reads its cell: the cell centre's distance from the sphere's centre
        cells = [(math.floor(x / h) + 0.5) * h for x in pts]
        r = np.array([math.sqrt((x - c) ** 2 + 2 * (h / 2) ** 2) for x in cells])
        T = np.array([p["r_%d_temperature" % k][-1] for k in range(count)])
        err = np.max(np.abs(T - self.exact(r, t)))
        return dict(value=err, reference=0.0, error=err, r=r, T=T, t_end=t, extra="")

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["r"], r["T"], "o-", ms=3, lw=0.8, label="%d cells" % n)
        rr = np.linspace(0.005, self.size / 2, 300)
        ax.plot(rr, self.exact(rr, runs[-1][1]["t_end"]), "k--", lw=1, label="series solution")
        ax.set_xlabel("distance from the centre [m]")
        ax.set_ylabel("temperature at t = %g s" % runs[-1][1]["t_end"])


class DropAtRest(Case):
    name = "drop_at_rest"
    title = "A neutrally buoyant immiscible drop at rest in a closed box of water"
    reference = "rest: the drop stays where it is, nothing moves"
    quantity = "drift of the drop's centre over 2 s under gravity, in cells (spurious speed alongside)"
    resolutions = [16, 32]
    threshold = 0.5  # cells
    unit = "cells"

    note = ("Gravity on and the drop as dense as the water around it, so the pressure is "
            "hydrostatic through the interface and nothing should move; nothing does (the "
            "largest speed is round-off). The case guards the immiscible constraint (Sec. 6) "
            "against driving a flow of its own; floe has no surface tension, so the spurious "
            "currents of a curved interface under surface tension are not what it measures.")
    def h(self, n):
        return 0.5 / n

    def scene(self, n):
        return "\n".join([
            "# A neutrally buoyant immiscible drop at the centre of a closed box full of water,",
            "# under gravity: the pressure is hydrostatic across the interface and nothing moves.",
            "domain: {size: [0.5, 0.5, 0.5], cell_size: %.17g}" % self.h(n),
            "materials:", "  water: {density: 1000}", "  oil: {density: 1000, immiscible: true}",
            "fluids:",
            "  - {shape: sphere, material: oil, center: [0.25, 0.25, 0.25], radius: 0.1}",
            "  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}",
            "time: {frames: 40, fps: 20}"]) + "\n"

    def analyse(self, out, n):
        b = read_csv(os.path.join(out, "bodies.csv"))
        d = read_csv(os.path.join(out, "diagnostics.csv"))
        c = np.stack([b["cx"], b["cy"], b["cz"]], axis=1)
        drift = np.max(np.linalg.norm(c - c[0], axis=1)) / self.h(n)
        vmax = np.max(d["max_speed"])
        return dict(value=drift, reference=0.0, error=drift, t=d["time"], v=d["max_speed"],
                    extra="largest particle speed %.2g m/s" % vmax)

    def plot(self, ax, runs):
        for n, r in runs:
            ax.semilogy(r["t"], np.maximum(r["v"], 1e-12), label="%d cells" % n, lw=1)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("largest particle speed [m/s]")
