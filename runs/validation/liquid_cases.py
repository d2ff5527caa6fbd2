"""Validation cases of a free liquid against theory, for validate.py: a tank's
standing wave (sloshing), the dam break on a dry bed (Ritter), Torricelli's
outflow through a slot, and a floating block (Archimedes)."""
import math
import os

import numpy as np

from case_base import Case, G, read_csv, frame_fields, frame_particles, column_heights, fit_oscillation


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
            "(the height: h times the fractions, each capped at 1). The frequency and the decay "
            "rate from a least-squares fit of the whole record: the mode decaying, the level's "
            "drift and the mode's second harmonic (fit_oscillation, tested on records of known "
            "frequency; the record's zero crossings, read before, moved with the tank's higher "
            "modes by 0.4 %). Linear theory has no damping; floe's runs lose amplitude at the "
            "decay rates above. The seeding's jitter scatters one run's frequency by 0.14 % at "
            "32 cells and 0.06 % at 64 (the standard deviation of 40 seeds), so a build or a "
            "setting is judged by the seeds' mean (runs/bench/seeds.sh): 40 seeds' -7.02 ± 0.17, "
            "-0.14 ± 0.02 and -0.13 ± 0.01 % at 16, 32 and 64 cells, 8 seeds' -0.10 ± 0.01 % at "
            "128 (the mean's standard error). Without the density projection -0.11 ± 0.03 and "
            "-0.40 ± 0.01 % at 32 and 64 cells (runs/bench/NOTES.md, 2026-12-25).")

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
        ref = self.omega()
        w, beta, _, _ = fit_oscillation(t, eta, ref)  # frequency and decay from the whole record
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
            "real orifice's velocity coefficient is 0.97-0.99; floe reaches 0.99 at 320 cells "
            "per metre (16 across the slot), 0.83 with 4 across it.")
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


class RayleighTaylor(Case):
    name = "rayleigh_taylor"
    title = "Rayleigh-Taylor: water over air, the first mode's growth"
    reference = ("linear theory, s^2 = k g (rho_w - rho_a) / (rho_w coth(k d) + rho_a coth(k d)), "
                 "a(t) = a0 cosh(s t) from rest")
    quantity = "growth rate s of the interface's first mode [1/s]"
    resolutions = [16, 32, 64]  # cells across the tank
    threshold = 0.10
    W, d, ka0, rho_w, rho_a, t_end, fps = 0.5, 0.5, 0.1, 1000.0, 1.2, 0.4, 100
    thick = 8  # cells between the front and back walls
    grow = 3.0  # the fit's window: until the mode is this many times its start

    note = ("A closed tank 8 cells thick between free-slip walls, water d = 0.5 m "
            "deep over as much air (the MultiFLIP air phase, 1.2 kg/m^3), the interface started "
            "at rest as d + a0 cos(pi x / W) in steps of one column of cells, k a0 = 0.1. The "
            "interface height of each column from the frames' particles (the water's depth: d "
            "times the column's share of the water particles), its first mode by projection on "
            "cos(pi x / W), and s from a least-squares fit of a0 cosh(s t) (a0 fitted too) while "
            "the mode is under three times its start (k a under 0.3, where linear theory "
            "holds to a few per cent). The seeding's jitter starts every other mode too: four "
            "seeds' rates span 3.3, 1.7 and 2.0 % of theory at 16, 32 and 64 cells (seed 1 in "
            "the table, the others below), so a difference under that between two builds is "
            "not a change (runs/bench/seeds.sh compares the seeds' means): 24 seeds' means "
            "-2.45 ± 0.33, -0.82 ± 0.21 and +0.29 ± 0.30 % at 16, 32 and 64 cells (the mean's "
            "standard error; runs/bench/NOTES.md, 2026-12-25). In a tank 2 cells "
            "thick, the other quasi-2-D cases' walls, where RK2 moves every particle, they "
            "spread about twice as far.")

    def h(self, n):
        return self.W / n

    def k(self):
        return math.pi / self.W

    def rate(self):
        k, c = self.k(), 1 / math.tanh(self.k() * self.d)
        return math.sqrt(k * G * (self.rho_w - self.rho_a) / ((self.rho_w + self.rho_a) * c))

    def variants(self):
        # The seeding's jitter starts every mode; other seeds show the spread it gives.
        return [("seed=%d" % s,) for s in (2, 3, 4)]

    def scene(self, n, variant=()):
        h = self.h(n)
        a0 = self.ka0 / self.k()
        lines = ["# A closed tank, a 2-D flow between free-slip walls: water over air, the",
                 "# interface d + a0 cos(pi x / W) in steps of one column of cells; air fills",
                 "# what the water leaves.",
                 "domain: {size: [%g, %g, %.17g], cell_size: %.17g}" % (self.W, 2 * self.d, self.thick * h, h),
                 "materials: {water: {density: %g}}" % self.rho_w,
                 "air: {density: %g}" % self.rho_a, "fluids:"]
        for i in range(n):
            y = self.d + a0 * math.cos(self.k() * (i + 0.5) * h)
            lines.append("  - {shape: box, material: water, min: [%.17g, %.17g, 0], max: [%.17g, %g, 1]}"
                         % (i * h, y, (i + 1) * h, 2 * self.d))
        lines.append("time: {frames: %d, fps: %d}" % (round(self.t_end * self.fps), self.fps))
        if variant:
            lines.append("flip: {seed: %s}" % variant[0].split("=")[1])
        return "\n".join(lines) + "\n"

    def modes(self, out, n):
        """(time, first mode) of every frame: each column's water depth from its
        share of the water's particles (d times count over the mean count), the
        interface 2 d minus that, projected on cos(k x): (2/n) sum (y_i - mean) cos(k x_i)."""
        h, t, a, water = self.h(n), [], [], None
        for time, (x, m) in frame_particles(out, "position", "material"):
            t.append(time)
            if water is None:  # the phase on top at the start
                water = max(np.unique(m), key=lambda k: x[m == k, 1].mean())
            col = np.minimum((x[m == water, 0] / h).astype(int), n - 1)
            count = np.bincount(col, minlength=n)
            y = -self.d * (count / count.mean() - 1)
            a.append(2 * np.mean(y * np.cos(self.k() * (np.arange(n) + 0.5) * h)))
        return np.array(t), np.array(a)

    def analyse(self, out, n):
        t, a = self.modes(out, n)
        past = np.where(a > self.grow * a[0])[0]
        m = np.arange(len(t)) < (past[0] if len(past) else len(t))
        # ln a = ln a0 + ln cosh(s t): for each s the best ln a0 is the mean residual.
        s_try = np.linspace(0.01, 3 * self.rate(), 30000)
        lc = np.log(np.cosh(np.outer(s_try, t[m])))
        res = np.log(a[m])[None, :] - lc
        cost = ((res - res.mean(axis=1, keepdims=True)) ** 2).sum(axis=1)
        s = s_try[np.argmin(cost)]
        ref = self.rate()
        return dict(value=s, reference=ref, error=abs(s - ref) / ref, t=t, a=a,
                    extra="fitted over %.2f s, k a from %.3f to %.3f"
                    % (t[m][-1], self.k() * a[0], self.k() * a[m][-1]))

    def plot(self, ax, runs):
        for n, r in runs:
            ax.plot(r["t"], r["a"] * 1e3, label="%d cells" % n, lw=1)
        t = runs[-1][1]["t"]
        a0 = self.ka0 / self.k()
        ax.plot(t, a0 * 1e3 * np.cosh(self.rate() * t), "k--", lw=1, label="linear theory")
        ax.set_yscale("log")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("first mode of the interface [mm]")
