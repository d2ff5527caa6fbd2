#!/usr/bin/env python3
"""floe against theory: every case is a scene with a known answer, run at two or
three resolutions, its error against the formula, the observed order and a plot.

  validate.py FLOE [--coarse] [--cases a,b] [--ranks N] [--backend B]
                   [--work DIR] [--doc docs/validation.md]

--coarse   each case at its coarsest resolution only; exits 1 when a case's
           error passes its threshold (what CI runs, `ctest -R validation`).
--reuse    analyse the runs already under --work instead of running them again.
Without it every resolution runs, and docs/validation.md and its plots
(docs/validation/*.png) are rewritten from the results.

Reads what a run writes (probes.csv, bodies.csv, diagnostics.csv, the frames'
grid fields); needs numpy, h5py and matplotlib (Debian: python3-numpy,
python3-h5py, python3-matplotlib).
"""
import argparse
import math
import os
import subprocess
import sys
import time

import numpy as np

G = 9.81


def read_csv(path):
    """A CSV's columns by name, as arrays."""
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: data[:, i] for i, n in enumerate(names)}


def frame_fields(out):
    """(time, fraction field z-y-x) of every frame of a run that wrote fields."""
    import h5py
    frames = sorted(os.listdir(os.path.join(out, "frames")))
    res = []
    for name in frames:
        with h5py.File(os.path.join(out, "frames", name), "r") as f:
            if "fields" in f:
                res.append((float(f.attrs["time"]), np.array(f["fields/fraction"])))
    return res


def column_heights(probe, name, count, h):
    """Liquid height [m] of a vertical probe line of `count` cell centres: h times
    the sum of the cells' fractions, each capped at 1 (FLIP bunching reads above 1)."""
    f = np.stack([probe["%s_%d_fraction" % (name, c)] for c in range(count)], axis=1)
    return h * np.minimum(f, 1.0).sum(axis=1)


def zero_crossings(t, y):
    """Times where y changes sign, linearly interpolated."""
    s = np.sign(y)
    i = np.where(s[:-1] * s[1:] < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


class Case:
    """A validation case: scene(n) at resolution n, analyse(out, n) -> dict with
    value, reference and error (relative), plus anything the plot wants."""
    name = ""
    title = ""
    reference = ""
    quantity = ""
    resolutions = []
    threshold = 0.05  # at the coarsest resolution, what CI holds it to
    unit = ""
    note = ""

    def h(self, n):
        raise NotImplementedError


# --- the cases ---------------------------------------------------------------

class Sloshing(Case):
    name = "sloshing"
    title = "Sloshing: a tank's first standing wave"
    reference = "linear wave theory, w^2 = g k tanh(k d), k = pi / L"
    quantity = "angular frequency of the first mode [rad/s]"
    resolutions = [16, 32, 64]  # cells along the tank
    threshold = 0.15
    L, d, A, ly = 1.0, 0.5, 0.04, 0.75

    note = ("A quasi-2-D tank (2 cells thick between free-slip walls), the surface started as "
            "d + A cos(pi x / L) with A/d = 0.08, read at the left wall from a column of probes "
            "(the height: h times the fractions, each capped at 1). The frequency from the zero "
            "crossings over three periods; the 32-cell run's 0.0 % is closer than its grid "
            "deserves (the 64-cell run's 0.7 % is the honest size of the error), so no order is "
            "read from it. Linear theory has no damping; floe's run at 16 and 32 cells loses "
            "amplitude at 0.04 1/s, at 64 none measurable.")
    def h(self, n):
        return self.L / n

    def omega(self):
        k = math.pi / self.L
        return math.sqrt(G * k * math.tanh(k * self.d))

    def scene(self, n):
        h = self.h(n)
        ny = round(self.ly / h)
        T = 2 * math.pi / self.omega()
        lines = ["# Quasi-2-D tank, surface d + A cos(pi x / L) in steps of one column of cells.",
                 "domain: {size: [%g, %g, %g], cell_size: %.17g}" % (self.L, ny * h, 2 * h, h),
                 "materials: {water: {density: 1000}}", "fluids:"]
        for i in range(n):
            top = self.d + self.A * math.cos(math.pi * (i + 0.5) * h / self.L)
            lines.append("  - {shape: box, material: water, min: [%.17g, 0, 0], max: [%.17g, %.17g, 1]}"
                         % (i * h, (i + 1) * h, top))
        lines += ["time: {frames: %d, fps: 30, max_dt: 0.01}" % math.ceil(3.5 * T * 30),
                  "probes: [{name: wall, from: [%.17g, %.17g, %.17g], to: [%.17g, %.17g, %.17g], count: %d}]"
                  % (h / 2, h / 2, h, h / 2, (ny - 0.5) * h, h, ny)]
        return "\n".join(lines) + "\n"

    def analyse(self, out, n):
        h = self.h(n)
        p = read_csv(os.path.join(out, "probes.csv"))
        t = p["time"]
        eta = column_heights(p, "wall", round(self.ly / h), h)
        eta = eta - eta.mean()
        z = zero_crossings(t, eta)
        period = 2 * np.mean(np.diff(z))
        w = 2 * math.pi / period
        # Decay: the largest |eta| of each half period, fitted as exp(-beta t).
        peaks_t, peaks = [], []
        for a, b in zip(z[:-1], z[1:]):
            m = (t > a) & (t < b)
            if m.any():
                k = np.argmax(np.abs(eta[m]))
                peaks_t.append(t[m][k])
                peaks.append(abs(eta[m][k]))
        beta = -np.polyfit(peaks_t, np.log(peaks), 1)[0] if len(peaks) > 2 else float("nan")
        ref = self.omega()
        return dict(value=w, reference=ref, error=abs(w - ref) / ref, t=t, eta=eta,
                    extra="decay rate %.3f 1/s (inviscid theory: 0)" % beta)

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["t"], r["eta"] * 1e3, label="%d cells" % n, lw=1)
        t = runs[-1][1]["t"]
        a0 = np.abs(runs[-1][1]["eta"][: max(1, len(t) // 20)]).max()
        ax.plot(t, a0 * 1e3 * np.cos(self.omega() * t), "k--", lw=1, label="linear theory")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("surface at the wall [mm]")


class DamBreak(Case):
    name = "dam_break"
    title = "Dam break on a dry bed (Ritter)"
    reference = "Ritter's shallow-water solution: depth h0/10 advances at (2 - 3/sqrt(10)) sqrt(g h0)"
    quantity = "speed of the point where the depth is h0/10 [m/s]"
    resolutions = [4, 8, 16]  # cells across the initial depth h0
    threshold = 0.30
    h0, x0, L, ly, t_end = 0.1, 0.5, 3.0, 0.25, 0.9

    note = ("A quasi-2-D channel; the depth from the frames' fraction field. Ritter's solution "
            "holds for shallow water on a frictionless dry bed: the front's tip thins to nothing, "
            "so the point where the depth is h0/10 is followed instead of the tip, from 0.3 s "
            "(t sqrt(g/h0) = 3, past the first vertical collapse) to 0.9 s. Near x = 0 the "
            "rarefaction has met the back wall by 0.5 s and the profile there is no longer "
            "Ritter's (left end of the plot).")
    def h(self, n):
        return self.h0 / n

    def speed(self):
        return (2 - 3 / math.sqrt(10)) * math.sqrt(G * self.h0)

    def scene(self, n):
        h = self.h(n)
        return "\n".join([
            "# Quasi-2-D channel, a column of water h0 deep released at t = 0.",
            "domain: {size: [%g, %g, %.17g], cell_size: %.17g}" % (self.L, self.ly, 2 * h, h),
            "materials: {water: {density: 1000}}",
            "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [%g, %g, 1]}]" % (self.x0, self.h0),
            "time: {frames: %d, fps: 20}" % round(self.t_end * 20),
            "output: {fields: [fraction]}"]) + "\n"

    def depth_profile(self, frac, h):
        return h * np.minimum(frac, 1.0).sum(axis=1).mean(axis=0)  # z, y, x -> x

    def level_point(self, depth, h, level):
        i = np.where(depth >= level)[0]
        if len(i) == 0:
            return float("nan")
        k = i[-1]
        if k + 1 >= len(depth):
            return (k + 0.5) * h
        # between the centres of cells k and k + 1
        return (k + 0.5 + (depth[k] - level) / (depth[k] - depth[k + 1])) * h

    def ritter(self, x, t):
        c0 = math.sqrt(G * self.h0)
        xi = (x - self.x0) / t
        return np.where(xi < -c0, self.h0, np.where(xi > 2 * c0, 0.0, (2 * c0 - xi) ** 2 / (9 * G)))

    def analyse(self, out, n):
        h = self.h(n)
        fr = frame_fields(out)
        ts, xs, profiles = [], [], []
        for t, f in fr:
            if t < 0.3 - 1e-9:
                continue
            d = self.depth_profile(f, h)
            ts.append(t)
            xs.append(self.level_point(d, h, self.h0 / 10))
            profiles.append((t, d))
        v = np.polyfit(ts, xs, 1)[0]
        ref = self.speed()
        t6, d6 = min(profiles, key=lambda p: abs(p[0] - 0.6))
        x = (np.arange(len(d6)) + 0.5) * h
        c0 = math.sqrt(G * self.h0)
        m = (x > self.x0 - c0 * t6) & (x < self.x0 + 2 * c0 * t6)
        l1 = np.mean(np.abs(d6[m] - self.ritter(x[m], t6))) / self.h0
        return dict(value=v, reference=ref, error=abs(v - ref) / ref, x=x, profile=d6, t6=t6,
                    extra="depth profile at t = %.2f s: mean |h - h_Ritter| = %.1f %% of h0"
                    % (t6, 100 * l1))

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["x"], r["profile"] * 1e3, label="%d cells in h0" % n, lw=1)
        r = runs[-1][1]
        ax.plot(r["x"], self.ritter(r["x"], r["t6"]) * 1e3, "k--", lw=1, label="Ritter")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("depth at t = %.2f s [mm]" % r["t6"])
        ax.set_xlim(0, self.x0 + 2.5 * math.sqrt(G * self.h0) * r["t6"])


class Torricelli(Case):
    name = "torricelli"
    title = "Torricelli: outflow through a slot in a tank wall"
    reference = "Torricelli, v = sqrt(2 g (H - y_slot)) with H the tank's level at that time"
    quantity = "jet speed just past the slot over the ideal one"
    resolutions = [80, 160, 320]  # cells per metre (the slot: 4, 8, 16 cells)
    threshold = 0.25
    wall, thick, y0, slot, H, lx, ly, t_end = 0.3, 0.04, 0.05, 0.05, 0.5, 1.0, 0.6, 0.5

    note = ("A quasi-2-D tank drains through a slot 0.05 m high in its 0.04 m wall; the jet "
            "speed is read by a probe half a slot past the wall at the slot's middle, the level "
            "by a column of probes inside the tank, from 0.15 s (the jet formed) to 0.5 s. A "
            "real orifice's velocity coefficient is 0.97-0.99; floe reaches 1.01 at 320 cells "
            "per metre (16 across the slot), 0.84 with 4 across it.")
    def h(self, n):
        return 1.0 / n

    def scene(self, n):
        h = self.h(n)
        a, b = self.wall, self.wall + self.thick
        return "\n".join([
            "# Quasi-2-D tank with a slot in its right wall, near the floor.",
            "domain: {size: [%g, %g, %.17g], cell_size: %.17g}" % (self.lx, self.ly, 2 * h, h),
            "materials: {water: {density: 1000}}",
            "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [%g, %g, 1]}]" % (a, self.H),
            "obstacles:",
            "  - {shape: box, min: [%g, 0, 0], max: [%g, %g, 1]}" % (a, b, self.y0),
            "  - {shape: box, min: [%g, %g, 0], max: [%g, %g, 1]}" % (a, self.y0 + self.slot, b, self.ly),
            "time: {frames: %d, fps: 40}" % round(self.t_end * 40),
            "probes:",
            "  - {name: jet, at: [%.17g, %.17g, %.17g]}" % (b + self.slot / 2, self.y0 + self.slot / 2, h),
            "  - {name: level, from: [0.15, %.17g, %.17g], to: [0.15, %.17g, %.17g], count: %d}"
            % (h / 2, h, self.ly - h / 2, h, round(self.ly / h))]) + "\n"

    def analyse(self, out, n):
        h = self.h(n)
        p = read_csv(os.path.join(out, "probes.csv"))
        t = p["time"]
        speed = np.hypot(p["jet_u"], p["jet_v"])
        level = column_heights(p, "level", round(self.ly / h), h)
        ideal = np.sqrt(2 * G * np.maximum(level - (self.y0 + self.slot / 2), 0))
        m = (t >= 0.15) & (t <= self.t_end)
        ratio = np.mean(speed[m] / ideal[m])
        return dict(value=ratio, reference=1.0, error=abs(ratio - 1.0), t=t, speed=speed,
                    ideal=ideal, extra="tank level %.3f -> %.3f m" % (level[0], level[-1]))

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["t"], r["speed"], label="%d cells/m" % n, lw=1)
        r = runs[-1][1]
        ax.plot(r["t"], r["ideal"], "k--", lw=1, label="sqrt(2 g (H - y))")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("jet speed [m/s]")


class Floating(Case):
    name = "floating_block"
    title = "A floating block: rest height and heave"
    reference = ("Archimedes: a block of half the water's density floats with its centre at the "
                 "water level, whatever its tilt (its centre halves its volume)")
    quantity = "rest height of the block's centre [m] (error: share of the block's height)"
    resolutions = [16, 24, 32]  # cells along the tank
    threshold = 0.02  # issue 42's target; 0.5 % at 16 cells in the square tank (2.5 % in the narrow one)
    # A square tank: the cube turns to a tilted pose whose width passes its edge (up to
    # its diagonal, 0.43 m), and a tank 0.375 m deep wedged it between the front and back
    # walls from 2.6 s on (kept inside particle by particle, runs/bench/NOTES.md 2026-12-24).
    lx, ly, lz, water, size, rho = 0.75, 0.75, 0.75, 0.3, 0.25, 500.0
    note = ("The water's volume is the particles' (exact); without the density projection "
            "(flip.density_projection 0) the block's centre sinks below the level that volume and "
            "the block make as FLIP bunches the water's particles and the cells they fill lose "
            "volume (filled_volume in diagnostics.csv); the projection, on by default, moves the "
            "particles back to rest density each step. The heave (the plot) has no "
            "formula here: the added mass of a box near walls is not known in closed form, and a "
            "cube of half the water's density also tilts (upright it is unstable): from its first "
            "trough to its second, 0.95 s at 16 cells, 1.08 s at 24 and 1.03 s at 32, so no heave "
            "period is compared. The tank is square (0.75 m each way): in one 0.375 m deep the "
            "tilted cube, wider than its edge, wedged between the front and back walls from 2.6 s "
            "on (kept inside them particle by particle), its rest height 2.5 / 0.6 / 1.0 % off "
            "and its filled volume 2.1 / 0.8 / 0.8 % lost at 3 s.")

    def h(self, n):
        return self.lx / n

    def level(self, water_volume):
        return (water_volume + 0.5 * self.size ** 3) / (self.lx * self.lz)

    def scene(self, n):
        h = self.h(n)
        start = self.level(self.lx * self.lz * self.water) + 0.03  # 3 cm above its rest height
        lo = [self.lx / 2 - self.size / 2, start - self.size / 2, self.lz / 2 - self.size / 2]
        return "\n".join([
            "# A pine block (500 kg/m^3) dropped 3 cm above its rest height into a tank.",
            "domain: {size: [%g, %g, %g], cell_size: %.17g}" % (self.lx, self.ly, self.lz, h),
            "materials:", "  water: {density: 1000}",
            "  pine: {density: %g, mode: rigid, alpha: 1.0}" % self.rho,
            "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [%g, %g, %g]}]"
            % (self.lx, self.water, self.lz),
            "bodies: [{shape: box, material: pine, min: [%.17g, %.17g, %.17g], max: [%.17g, %.17g, %.17g]}]"
            % (lo[0], lo[1], lo[2], lo[0] + self.size, lo[1] + self.size, lo[2] + self.size),
            "time: {frames: 60, fps: 20}"]) + "\n"

    def analyse(self, out, n):
        b = read_csv(os.path.join(out, "bodies.csv"))
        d = read_csv(os.path.join(out, "diagnostics.csv"))
        t, y = b["time"], b["cy"]
        rest = np.mean(y[t > 2.0])
        ref = self.level(d["liquid_volume"][0])
        lost = 1 - d["filled_volume"][-1] / d["filled_volume"][0]
        self.ref_level = ref
        return dict(value=rest, reference=ref, error=abs(rest - ref) / self.size, t=t, y=y,
                    extra="filled volume lost %.1f %%" % (100 * lost))

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["t"], r["y"], label="%d cells" % n, lw=1)
        ax.axhline(runs[-1][1]["reference"], color="k", ls="--", lw=1, label="Archimedes")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("block centre height [m]")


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
    threshold = 0.25
    radius, turns = 0.2, 1
    note = ("A ball of water of radius 0.2 m turning once a second about y in the middle of a "
            "3 x 1 x 3 m box, alone. Without surface tension the spin flattens it (its poles "
            "fall in, its equator flies out) into a disc under 2 cells thick by 0.5 s at 64 "
            "cells, which reaches 1.0-1.15 m from the axis in the turn, short of the walls (a 2 m "
            "box's were reached at 0.9 s). Most of the loss comes as it flattens, in the first "
            "0.4 s; with the defaults L then rises again by 0.03 of the start's after 0.7 s, "
            "which nothing acts to give. FLIP's increment on the air faces beside the liquid "
            "(flip.consistent_increment) and the step's split (flip.predict_pressure) each take "
            "a share; with both, pure FLIP and no density projection the ball keeps 0.910 at "
            "the default CFL number, 0.960 at half of it and 0.985 at a quarter (64 cells), "
            "while a column turning rigidly (a steady flow, its free surface a circle) keeps "
            "0.996 over 12 steps at CFL 2 so: what is left is a time error of the flattening "
            "flow, first order in dt, not traced further (runs/bench/NOTES.md, 2026-12-24). "
            "Far from conserved at these grids with the defaults: this case does not pass 5 %.")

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
        import h5py
        t, L = [], []
        for name in sorted(os.listdir(os.path.join(out, "frames"))):
            with h5py.File(os.path.join(out, "frames", name), "r") as f:
                x = np.array(f["particles/position"], dtype=float)
                v = np.array(f["particles/velocity"], dtype=float)
                t.append(float(f.attrs["time"]))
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


CASES = [Sloshing(), DamBreak(), Torricelli(), Floating(), Spin(), LiquidSpin(), HeatSlab(),
         HeatSphere(), DropAtRest()]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_cases  # noqa: E402  (sources, sinks, open faces, mesh obstacles: built on this module's Case)
CASES += scene_cases.cases(sys.modules[__name__])


# --- running -----------------------------------------------------------------

def run_case(args, case, n, variant=None):
    tag = "%s_%d%s" % (case.name, n, "_" + "_".join(variant) if variant else "")
    work = os.path.join(args.work, tag)
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene.yaml")
    with open(scene, "w") as f:
        f.write(case.scene(n, variant) if variant else case.scene(n))
    out = os.path.join(work, "out")
    cmd = [args.floe, "run", scene, "--quiet", "--out", out]
    if args.backend:
        cmd += ["--backend", args.backend]
    for kv in args.set:
        cmd += ["--set", kv]
    if args.ranks > 1:
        cmd = ["mpirun", "-n", str(args.ranks)] + cmd
    t0 = time.time()
    reuse = args.reuse and os.path.exists(os.path.join(out, "diagnostics.csv"))
    if not reuse:
        with open(os.path.join(work, "run.log"), "w") as log:
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        if rc != 0:
            raise RuntimeError("%s: floe exited %d (see %s/run.log)" % (tag, rc, work))
    r = case.analyse(out, n)
    r["seconds"] = time.time() - t0
    return r


def order(runs, case):
    """Observed order from the two finest resolutions, log(e1/e2) / log(h1/h2),
    as text; a dash where the errors do not fall from grid to grid."""
    errs = [r["error"] for _, r in runs]
    if len(runs) < 2 or min(errs) <= 0 or any(b >= a for a, b in zip(errs, errs[1:])):
        return "-"
    (n1, r1), (n2, r2) = runs[-2], runs[-1]
    return "%.2f" % (math.log(r1["error"] / r2["error"]) / math.log(case.h(n1) / case.h(n2)))


def cell(text):
    """Text for a markdown table cell (a bar would end the cell)."""
    return str(text).replace("|", "\\|")


def fmt_err(case, e):
    return ("%.2f %s" % (e, case.unit)) if case.unit else ("%.1f %%" % (100 * e))


def write_doc(args, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    docdir = os.path.dirname(os.path.abspath(args.doc))
    figdir = os.path.join(docdir, "validation")
    os.makedirs(figdir, exist_ok=True)
    lines = ["# Validation against theory", "",
             "Every case below is a scene whose answer a formula gives, run at two or three",
             "resolutions by `runs/validation/validate.py` (which wrote this page and its plots);",
             "CI runs each at its coarsest resolution and fails when the error passes the",
             "threshold in the last column. Errors are relative to the reference unless a unit is",
             "given; the observed order is log(e1/e2)/log(h1/h2) of the two finest resolutions.",
             "", "Run: %s, %s, %d rank(s)." % (args.device, args.backend or "default backend", args.ranks), "",
             "| case | reference | quantity | floe (finest) | reference value | error per resolution | observed order | below 5 % from | CI threshold |",
             "|---|---|---|---|---|---|---|---|---|"]
    for case, runs, variants in results:
        errs = ", ".join("%s: %s" % (n, fmt_err(case, r["error"])) for n, r in runs)
        below = next((str(n) for n, r in runs if r["error"] < 0.05), "not reached")
        if case.unit:
            below = next((str(n) for n, r in runs if r["error"] < 0.5), "not reached") + " (0.5 cell)"
        fin = runs[-1][1]
        lines.append("| %s | %s | %s | %.4g | %.4g | %s | %s | %s | %s |" % (
            cell(case.title), cell(case.reference), cell(case.quantity), fin["value"], fin["reference"],
            errs, order(runs, case), below, fmt_err(case, case.threshold)))
    reached = [c.title for c, runs, _ in results
               if any(r["error"] < (0.5 if c.unit else 0.05) for _, r in runs)]
    missed = [c.title for c, runs, _ in results if c.title not in reached]
    lines += ["", "%d of %d cases come within 5 %% (half a cell for the drift) at the grids run%s" % (
        len(reached), len(results), "; these do not: " + "; ".join(missed) + "." if missed else "."), ""]
    for case, runs, variants in results:
        fig, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
        case.plot(ax, runs)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax.set_title(case.title, fontsize=10)
        fig.savefig(os.path.join(figdir, case.name + ".png"), dpi=110)
        plt.close(fig)
        lines += ["## " + case.title, ""]
        lines.append("Resolutions (cells): %s; %s." % (
            ", ".join(str(n) for n, _ in runs),
            "; ".join("%s: %s" % (n, r["extra"]) for n, r in runs if r["extra"])) if any(
            r["extra"] for _, r in runs) else "Resolutions (cells): %s." % ", ".join(str(n) for n, _ in runs))
        if variants:
            lines.append("")
        for variant, vr in variants:
            lines.append("- %s: %s." % (" / ".join(variant), "; ".join(
                "%s cells: error %s, %s" % (n, fmt_err(case, r["error"]), r["extra"]) for n, r in vr)))
        if case.note:
            lines += ["", case.note]
        lines += ["", "![%s](validation/%s.png)" % (case.name, case.name), ""]
    with open(args.doc, "w") as f:
        f.write("\n".join(lines))
    print("written: %s and %s/*.png" % (args.doc, figdir))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("floe")
    ap.add_argument("--coarse", action="store_true")
    ap.add_argument("--cases", default="")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--backend", default="")
    ap.add_argument("--set", action="append", default=[],
                    help="KEY=VALUE given to every run (e.g. flip.transfer=apic)")
    ap.add_argument("--work", default="out/validation")
    ap.add_argument("--doc", default=os.path.join(os.path.dirname(__file__), "..", "..", "docs", "validation.md"))
    ap.add_argument("--device", default="")
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    args.floe = os.path.abspath(args.floe)
    if not args.device:
        import platform
        args.device = "%s, %d cores" % (platform.processor() or platform.machine(), os.cpu_count())
    chosen = [c for c in CASES if not args.cases or c.name in args.cases.split(",")]
    failed, results = [], []
    for case in chosen:
        res = case.resolutions[:1] if args.coarse else case.resolutions
        runs = []
        for n in res:
            r = run_case(args, case, n)
            runs.append((n, r))
            ok = r["error"] <= case.threshold or n != case.resolutions[0]
            print("%-15s %4d  value %-10.5g reference %-10.5g error %-9s %5.1f s  %s%s" % (
                case.name, n, r["value"], r["reference"], fmt_err(case, r["error"]), r["seconds"],
                r["extra"], "" if ok else "  FAILS its threshold " + fmt_err(case, case.threshold)),
                flush=True)
            if not ok:
                failed.append(case.name)
        variants = []
        if hasattr(case, "variants") and not args.coarse:
            for variant in case.variants():
                vr = [(n, run_case(args, case, n, variant)) for n in res]
                for n, r in vr:
                    print("%-15s %4d  %s: error %s  %s" % (case.name, n, "/".join(variant),
                                                           fmt_err(case, r["error"]), r["extra"]))
                variants.append((variant, vr))
        results.append((case, runs, variants))
    if not args.coarse:
        write_doc(args, results)
    if failed:
        print("validation: FAILED %s" % ", ".join(failed))
        return 1
    print("validation: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
