"""Validation cases of what production scenes are made of (sources, sinks, open
faces, mesh obstacles), for validate.py: cases(v) builds them on validate.py's
own Case and readers (v is that module), so this file imports nothing from it
and it imports this one."""
import math
import os

import numpy as np


def cases(v):
    G = v.G

    class Inflow(v.Case):
        name = "inflow"
        title = "Inflow and outflow: the volume is what came in less what went out"
        reference = ("conservation: filled volume = its first value + emitted - removed; "
                     "emitted = rate x time")
        quantity = ("largest |filled / (first + emitted - removed) - 1| over the run, first the "
                    "filled volume at the first step (emitted against rate x time, and the "
                    "same held against the particles' volume, alongside)")
        resolutions = [40, 80]  # cells along the tank
        threshold = 0.01  # issue 43's 1 %: 0.51 % at 40 cells, 0.66 % at 80
        lx, ly, lz, depth, rate, t_on, t_end = 0.4, 0.4, 0.1, 0.15, 0.004, 1.0, 2.0
        speed = 0.2  # m/s

        note = ("A quasi-2-D tank of still water (0.15 m deep, 0.4 m long, 0.1 m thick) with a "
                "source 0.05 m square at its floor on the left, letting in 4 litres a second "
                "at 0.2 m/s for 1 s, and a drain at its floor on the right (a sink 0.05 by 0.02 m "
                "and 0.0125 m high), which takes whatever enters it. What came in and what went out are counted "
                "particle by particle (diagnostics.csv: emitted_volume, removed_volume); the "
                "cells the liquid fills (filled_volume, from the level set) are held against "
                "them at every step, from the filled volume of the first step (less what that "
                "step let in): the level set counts a surface cell by its share, so the filled "
                "volume starts below the particles' own volume (0.32 % at 40 cells, 0.40 % at 80, "
                "the tank at rest), an offset of the measure, not a volume lost; held against "
                "the particles' volume instead, the largest departure is the second figure "
                "alongside. The source's count is its rate times the time to a particle.")

        def h(self, n):
            return self.lx / n

        def scene(self, n):
            h = self.h(n)
            return "\n".join([
                "# A tank with a submerged inflow on the left and a sink on the right.",
                "domain: {size: [%g, %g, %g], cell_size: %.17g}" % (self.lx, self.ly, self.lz, h),
                "materials: {water: {density: 1000}}",
                "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [%g, %g, %g]}]"
                % (self.lx, self.depth, self.lz),
                "sources: [{shape: box, material: water, min: [0, 0, 0], max: [0.05, 0.05, %g], "
                "velocity: [%g, 0, 0], rate: %g, end: %g}]" % (self.lz, self.speed, self.rate,
                                                              self.t_on),
                "sinks: [{shape: box, min: [0.35, 0, 0.04], max: [0.4, 0.0125, 0.06]}]",
                "time: {frames: %d, fps: 20}" % round(self.t_end * 20)]) + "\n"

        def analyse(self, out, n):
            d = v.read_csv(os.path.join(out, "diagnostics.csv"))
            t, filled = d["time"], d["filled_volume"]
            net = d["emitted_volume"] - d["removed_volume"]  # what came in less what went out
            ratio = filled / (filled[0] - net[0] + net)
            err = float(np.max(np.abs(ratio - 1)))
            by_count = d["liquid_volume"][0] - net[0] + net  # the particles' volume
            err_count = float(np.max(np.abs(filled / by_count - 1)))
            emitted = d["emitted_volume"][-1]
            return dict(value=err, reference=0.0, error=err, t=t, ratio=ratio,
                        extra="emitted %.6g m^3 against rate x time %.6g, removed %.4g m^3; "
                        "against the particles' volume %.1f %%" % (
                            emitted, self.rate * min(t[-1], self.t_on), d["removed_volume"][-1],
                            100 * err_count))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.plot(r["t"], 100 * (r["ratio"] - 1), label="%d cells" % n, lw=1)
            ax.axhline(0, color="k", lw=0.8, ls="--")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("filled / (first + in - out) - 1 [%]")

    class OpenDrain(v.Torricelli):
        name = "open_drain"
        title = "Torricelli through an open face: a tank drains out of the domain"
        reference = ("Torricelli, outflow speed sqrt(2 g (H - y_slot)) with H the tank's level "
                     "at that time")
        quantity = ("speed at the exit, in the slot's last cell at its middle, over the ideal "
                    "(the discharge coefficient alongside)")
        resolutions = [80, 160]  # cells per metre (the slot: 4, 8 cells)
        threshold = 0.15  # 9.3 % at 80 cells per metre, 1.1 % at 160
        # Torricelli's tank, its wall 0.0375 m thick (a whole number of cells), the domain
        # ending at the wall's outer face.
        thick, t0 = 0.0375, 0.15
        lx = v.Torricelli.wall + thick

        note = ("The Torricelli case's tank, cut off where its wall ends: the domain's "
                "x_max face is open (pressure 0 past it), so the water leaves through the slot "
                "and out of the run. The exit speed is read by a probe in the slot's last cell "
                "at its middle, the level by a column of probes in the tank, from 0.15 s (the "
                "flow formed) to 0.5 s. The discharge coefficient is the removed volume's rate "
                "(diagnostics.csv: removed_volume) over the slot's area times the ideal speed: "
                "a sharp-edged slot shorter than it is high contracts the flow inside it, and "
                "a real one discharges 0.6-0.8 of the ideal.")

        def scene(self, n):
            h, b = self.h(n), self.wall + self.thick
            text = v.Torricelli.scene(self, n)
            text = text.replace("cell_size: %.17g}" % h, "cell_size: %.17g, open: [x_max]}" % h)
            # The jet probe: in the slot's last cell (past the wall is out of the domain).
            jet = "{name: jet, at: [%.17g," % (b + self.slot / 2)
            assert jet in text and "open: [x_max]" in text
            return text.replace(jet, "{name: jet, at: [%.17g," % (b - h / 2))

        def analyse(self, out, n):
            h = self.h(n)
            d = v.read_csv(os.path.join(out, "diagnostics.csv"))
            p = v.read_csv(os.path.join(out, "probes.csv"))
            t = p["time"]
            level = v.column_heights(p, "level", round(self.ly / h), h)
            ideal = np.sqrt(2 * G * np.maximum(level - (self.y0 + self.slot / 2), 0))
            speed = np.hypot(p["jet_u"], p["jet_v"])
            m = (t >= self.t0) & (t <= self.t_end)
            ratio = float(np.mean(speed[m] / ideal[m]))
            # The discharge: the removed volume's rate over 0.02 s (a particle at a time is noise).
            grid = np.arange(self.t0, self.t_end + 1e-9, 0.02)
            q = np.diff(np.interp(grid, d["time"], d["removed_volume"])) / np.diff(grid)
            mid = 0.5 * (grid[1:] + grid[:-1])
            cd = float(np.mean(q / (self.slot * 2 * h * np.interp(mid, t, ideal))))
            return dict(value=ratio, reference=1.0, error=abs(ratio - 1.0), t=t, speed=speed,
                        ideal=ideal, extra="discharge coefficient %.2f, tank level %.3f -> %.3f m" % (
                            cd, level[0], level[-1]))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.plot(r["t"], r["speed"], label="%d cells/m" % n, lw=1)
            r = runs[-1][1]
            ax.plot(r["t"], r["ideal"], "k--", lw=1, label="sqrt(2 g (H - y))")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("exit speed [m/s]")

    class MeshSlope(v.Case):
        name = "mesh_slope"
        title = "A still pool over a mesh slope"
        reference = "rest: hydrostatic pressure rho g (H - y) along the slope, nothing moving"
        quantity = ("largest |p - rho g (H - y)| at 7 points just above the slope over rho g H, "
                    "at the end (the largest speed alongside)")
        resolutions = [32, 64]  # cells along the pool
        threshold = 0.02
        lx, ly, lz, depth, t_end = 0.4, 0.3, 0.1, 0.2, 2.0
        mesh = os.path.join(os.path.dirname(os.path.abspath(__file__)), "slope.obj")

        note = ("Water 0.2 m deep at rest over a slope rising from the floor at x = 0.4 m to "
                "0.15 m at x = 0 (runs/validation/slope.obj, a closed prism reaching past the "
                "walls), an obstacle of shape mesh: the cells it leaves no face of open are solid, "
                "the cells it cuts count their open share in the liquid's fraction, and the "
                "particles are kept out along its distance's gradient. The pressure is read at "
                "7 points a cell above the slope, in the cell that holds each, against rho g "
                "(H - y_cell) with H the pool's level from a column of probes (from its first "
                "liquid cell up); the largest "
                "particle speed over the 2 s says how still it stays. The pressure solve weighs "
                "each face between two open cells by the share of it the slope leaves open, "
                "from the distance at its corners (cut faces), a cell whose centre the slope "
                "holds among them: no staircase.")

        def h(self, n):
            return self.lx / n

        def points(self, n):
            h = self.h(n)
            return [(0.05 + 0.05 * c, 0.15 * (0.4 - (0.05 + 0.05 * c)) / 0.4 + h) for c in range(7)]

        def scene(self, n):
            h = self.h(n)
            lines = [
                "# Still water over a slope that is a mesh obstacle.",
                "domain: {size: [%g, %g, %g], cell_size: %.17g}" % (self.lx, self.ly, self.lz, h),
                "materials: {water: {density: 1000}}",
                "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [%g, %g, %g]}]"
                % (self.lx, self.depth, self.lz),
                "obstacles: [{shape: mesh, file: %s, center: [0.2, 0.059375, 0.05], size: 0.5}]"
                % self.mesh,
                "time: {frames: %d, fps: 20}" % round(self.t_end * 20),
                "probes:",
                "  - {name: level, from: [0.375, %.17g, 0.05], to: [0.375, %.17g, 0.05], count: %d}"
                % (h / 2, self.ly - h / 2, round(self.ly / h))]
            for c, (x, y) in enumerate(self.points(n)):
                lines.append("  - {name: p%d, at: [%.17g, %.17g, 0.05]}" % (c, x, y))
            return "\n".join(lines) + "\n"

        def analyse(self, out, n):
            h = self.h(n)
            p = v.read_csv(os.path.join(out, "probes.csv"))
            d = v.read_csv(os.path.join(out, "diagnostics.csv"))
            # The level: the column's cells from its first liquid one up (those below it
            # are the slope's), each its fraction capped at 1, over that cell's floor.
            f = np.minimum([p["level_%d_fraction" % c][-1] for c in range(round(self.ly / h))], 1)
            j0 = int(np.argmax(f > 0.5))
            H = h * (j0 + f[j0:].sum())
            rho = 1000.0
            ys = np.array([(math.floor(y / h) + 0.5) * h for _, y in self.points(n)])
            meas = np.array([p["p%d_pressure" % c][-1] for c in range(7)])
            ideal = rho * G * (H - ys)
            err = float(np.max(np.abs(meas - ideal)) / (rho * G * H))
            late = d["time"] >= 1.0
            return dict(value=err, reference=0.0, error=err, t=d["time"], v=d["max_speed"],
                        extra="level %.4f m; largest speed %.3f m/s, after 1 s %.4f m/s" % (
                            H, np.max(d["max_speed"]), np.max(d["max_speed"][late])))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.semilogy(r["t"], np.maximum(r["v"], 1e-9), label="%d cells" % n, lw=1)
            ax.set_xlabel("time [s]")
            ax.set_ylabel("largest particle speed [m/s]")

    class Wavemaker(v.Case):
        name = "wavemaker"
        title = "A piston wavemaker: the height of the waves a moving paddle makes"
        reference = ("linear piston wavemaker theory (Dean & Dalrymple 1991, Sec. 6.2): "
                     "H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd), w^2 = g k tanh kd")
        quantity = "wave height 1.2 m down the flume over the theory's"
        resolutions = [80, 160]  # cells per metre (the depth: 16, 32 cells)
        threshold = 0.15  # 0.5 % at 80 cells per metre, 5.2 % at 160
        lx, ly, d, A, T, x_probe, t0, t_end = 3.0, 0.4, 0.2, 0.01, 1.0, 1.25, 2.5, 4.5
        mesh = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paddle.obj")

        note = ("A quasi-2-D flume 3 m long, water 0.2 m deep, a paddle (runs/validation/"
                "paddle.obj, an obstacle of shape mesh with motion oscillate) moving back and "
                "forth by 0.01 m once a second: a stroke S of 0.02 m. The paddle's velocity "
                "sets the normal velocity of the faces it covers. The wave height is the mean "
                "crest-to-trough height of the level, from a column of probes 1.2 m down the "
                "flume, between 2.5 and 4.5 s: after the waves arrive, before the far wall's "
                "reflection returns. Linear theory gives H / S = 1.015 here (kd = 1.04, "
                "H/L = 0.017); floe's H/S is 1.036 at 80 cells per metre and 1.075 at 160, a "
                "height that round-off alone has moved by 1 % at 160 (runs/bench/NOTES.md, "
                "2026-12-25).")

        def h(self, n):
            return 1.0 / n

        def k(self):
            w = 2 * math.pi / self.T
            k = w * w / G
            for _ in range(100):  # w^2 = g k tanh(k d), by fixed point
                k = w * w / (G * math.tanh(k * self.d))
            return k

        def ideal(self):
            kd2 = 2 * self.k() * self.d
            return 2 * self.A * 2 * (math.cosh(kd2) - 1) / (math.sinh(kd2) + kd2)

        def scene(self, n):
            h = self.h(n)
            return "\n".join([
                "# A piston wavemaker at one end of a quasi-2-D flume.",
                "domain: {size: [%g, %g, %.17g], cell_size: %.17g}" % (self.lx, self.ly, 2 * h, h),
                "materials: {water: {density: 1000}}",
                "fluids: [{shape: box, material: water, min: [0.05, 0, 0], max: [%g, %g, 1]}]"
                % (self.lx, self.d),
                "obstacles: [{shape: mesh, file: %s, center: [0.03, 0.25, %.17g], size: 0.6, "
                "motion: {oscillate: {amplitude: [%g, 0, 0], period: %g}}}]" % (
                    self.mesh, h, self.A, self.T),
                "time: {frames: %d, fps: 20, max_dt: 0.01}" % round(self.t_end * 20),
                "probes:",
                "  - {name: level, from: [%g, %.17g, %.17g], to: [%g, %.17g, %.17g], count: %d}"
                % (self.x_probe, h / 2, h, self.x_probe, self.ly - h / 2, h, round(self.ly / h))]) + "\n"

        def analyse(self, out, n):
            h = self.h(n)
            p = v.read_csv(os.path.join(out, "probes.csv"))
            t = p["time"]
            level = v.column_heights(p, "level", round(self.ly / h), h)
            m = (t >= self.t0) & (t <= self.t_end)
            # Crest-to-trough, period by period: the largest less the smallest in each.
            heights = []
            for a in np.arange(self.t0, self.t_end - self.T + 1e-9, self.T):
                w = (t >= a) & (t < a + self.T)
                heights.append(level[w].max() - level[w].min())
            H = float(np.mean(heights))
            ideal = self.ideal()
            return dict(value=H, reference=ideal, error=abs(H / ideal - 1), t=t, level=level,
                        extra="H %.4f m against %.4f m (H/S %.3f against %.3f)" % (
                            H, ideal, H / (2 * self.A), ideal / (2 * self.A)))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.plot(r["t"], r["level"], label="%d cells/m" % n, lw=1)
            for sgn in (1, -1):
                ax.axhline(self.d + sgn * self.ideal() / 2, color="k", lw=0.8, ls="--")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("level 1.2 m down the flume [m]")

    class Piston(v.Case):
        name = "piston"
        title = "A piston pushing a channel of water: momentum as the pushed volume says"
        reference = ("incompressible plug flow: the liquid ahead of a piston at U moves at U, "
                     "momentum rho U V, outflow U A")
        quantity = "the liquid's momentum over rho U V at the end (the outflow over U A alongside)"
        resolutions = [8, 16]  # cells across the channel
        threshold = 0.05  # 0.2 % at 8 cells
        lx, w, U, t_end = 0.5, 0.1, 0.2, 0.5
        mesh = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plate.obj")

        note = ("A channel 0.5 m long and 0.1 m square, full of water ahead of a plate "
                "(runs/validation/plate.obj, an obstacle of shape mesh with motion velocity "
                "0.2 m/s), no gravity, its far end open (domain.open): the liquid cannot "
                "compress, so all of it moves at the plate's speed and leaves at speed times "
                "area. The momentum is summed over the particles of the last frame (each of "
                "mass rho h^3 / ppc); the outflow is the removed volume's rate over the run.")

        def h(self, n):
            return self.w / n

        def scene(self, n):
            h = self.h(n)
            return "\n".join([
                "# A plate pushing a channel full of water out of its open end.",
                "domain: {size: [%g, %g, %g], cell_size: %.17g, open: [x_max]}" % (
                    self.lx, self.w, self.w, h),
                "gravity: [0, 0, 0]",
                "materials: {water: {density: 1000}}",
                "fluids: [{shape: box, material: water, min: [0.05, 0, 0], max: [%g, %g, %g]}]" % (
                    self.lx, self.w, self.w),
                "obstacles: [{shape: mesh, file: %s, center: [0.02, 0.05, 0.05], size: 0.2, "
                "motion: {velocity: [%g, 0, 0]}}]" % (self.mesh, self.U),
                "time: {frames: %d, fps: 20}" % round(self.t_end * 20)]) + "\n"

        def analyse(self, out, n):
            import h5py
            d = v.read_csv(os.path.join(out, "diagnostics.csv"))
            last = sorted(os.listdir(os.path.join(out, "frames")))[-1]
            with h5py.File(os.path.join(out, "frames", last), "r") as f:
                u = np.array(f["particles/velocity"])[:, 0]
            ratio = float(np.mean(u) / self.U)  # momentum / (rho U V): every particle alike
            q = d["removed_volume"][-1] / d["time"][-1] / (self.U * self.w * self.w)
            return dict(value=ratio, reference=1.0, error=abs(ratio - 1), t=d["time"],
                        V=d["liquid_volume"],
                        extra="outflow %.3f of U A; liquid speed spread %.4f m/s" % (
                            q, float(np.std(u))))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.plot(r["t"], r["V"] * 1000, label="%d cells" % n, lw=1)
            r = runs[-1][1]
            ax.plot(r["t"], 1000 * (self.w * self.w * (self.lx - 0.05) - self.U * self.w * self.w * r["t"]),
                    "k--", lw=1, label="first - U A t")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("liquid volume [L]")

    class MeshGap(Piston):
        name = "mesh_gap"
        title = "A gap a mesh narrows: the liquid crosses it at its true width"
        reference = ("continuity: liquid pushed through a gap of width b in a channel of width w "
                     "crosses it w / b times as fast as the channel brings it")
        quantity = "the mean speed across the gap over the mean across the channel ahead of it, over w / b"
        resolutions = [8, 16]  # cells across the channel
        threshold = 0.02  # a staircase gap, 6 cells for 5.8 (12 for 11.6), reads 3.4 % slow
        top = 0.0275  # the block's face: 2.2 cells up at 8 cells, 4.4 at 16
        t0, t_end = 0.15, 0.3
        lx = 0.7
        block = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gap_block.obj")

        note = ("The piston's channel, 0.7 m long, with a still block (runs/validation/"
                "gap_block.obj, an obstacle of shape mesh): a ramp from the floor at x = 0.15 m "
                "up to 0.0275 m at 0.25 m, flat to 0.4 m, down to the floor at 0.5 m, narrowing "
                "the channel to b = 0.0725 m of its w = 0.1 m. Its face lies 0.3 and 0.1 of a "
                "cell short of the centres of the cells it cuts at 8 and 16 cells across, where "
                "a staircase of cells makes the gap 6 and 12 cells wide for 5.8 and 11.6. Two "
                "probe lines through the cell centres across the channel, ahead of the block "
                "(x = 0.12 m) and in the gap (x = 0.33 m), read the grid's velocity; the gap's "
                "mean weighs each cell by the length of it the block leaves open (from the "
                "geometry), the channel's all alike; their ratio is averaged over t = 0.15 to "
                "0.3 s. Past the block the channel is no reference: the liquid leaves the "
                "down-ramp with a hollow behind it and, open at its end, moves 6 % faster than "
                "what the gap lets through at 16 cells; nor are the particles' mean speeds, "
                "whose density ahead of and in the gap differed by up to 13 % after the "
                "plate's first push.")

        def scene(self, n):
            h = self.h(n)
            text = Piston.scene(self, n).replace(
                "}}]\ntime", "}}, {shape: mesh, file: %s, center: [0.325, %.17g, 0.05], "
                "size: 0.35}]\ntime" % (self.block, self.top - 0.03875))  # the mesh's top at 0.0275
            lines = ["probes:"]
            for name, x in (("gap", 0.33), ("ahead", 0.12)):
                lines.append("  - {name: %s, from: [%g, %.17g, 0.05], to: [%g, %.17g, 0.05], "
                             "count: %d}" % (name, x, h / 2, x, self.w - h / 2, n))
            return text + "\n".join(lines) + "\n"

        def analyse(self, out, n):
            h = self.h(n)
            d = v.read_csv(os.path.join(out, "diagnostics.csv"))
            p = v.read_csv(os.path.join(out, "probes.csv"))
            t = p["time"]
            # The open length of each cell across the gap, from the block's face.
            open_len = np.clip((np.arange(n) + 1) * h - self.top, 0, h)
            gap = sum(p["gap_%d_u" % j] * open_len[j] for j in range(n)) / (self.w - self.top)
            ahead = sum(p["ahead_%d_u" % j] for j in range(n)) / n
            m = (t >= self.t0) & (t <= self.t_end)
            ideal = self.w / (self.w - self.top)
            ratio = float(np.mean(gap[m] / ahead[m]) / ideal)
            return dict(value=ratio, reference=1.0, error=abs(ratio - 1), t=t, V=gap / ahead,
                        extra="ahead %.4f m/s, in the gap %.4f m/s (w / b = %.4f)" % (
                            float(np.mean(ahead[m])), float(np.mean(gap[m])), ideal))

        def plot(self, ax, runs):
            for n, r in runs:
                ax.plot(r["t"], r["V"], label="%d cells" % n, lw=1)
            ax.axhline(self.w / (self.w - self.top), color="k", lw=0.8, ls="--", label="w / b")
            ax.axhline(self.w / (round((self.w - self.top) / (self.w / 8)) * self.w / 8),
                       color="0.5", lw=0.8, ls=":", label="a staircase's, 8 cells")
            ax.set_ylim(1.2, 1.5)
            ax.set_xlabel("time [s]")
            ax.set_ylabel("speed in the gap over ahead of it")

    class MeshGapPast(MeshGap):
        name = "mesh_gap_past"
        title = "A gap a mesh narrows past its cells' centres"
        threshold = 0.02  # 0.0 % at 8 cells, 1.6 % at 16 (the staircase read 3.5 / 3.3 %)
        top = 0.0225  # 1.8 cells up at 8 cells, 3.6 at 16: past the cut cells' centres

        note = ("The gap case with the block 5 mm lower, its face 0.0225 m up: 0.3 and 0.1 "
                "of a cell past the centres of the cells it cuts at 8 and 16 cells across, "
                "where a staircase of cells whose centre it holds made the gap 6 and 12 "
                "cells wide for 6.2 and 12.4 (read 3.5 and 3.3 % slow before the cut cells "
                "past their centre were kept open).")

    return [Inflow(), OpenDrain(), MeshSlope(), Wavemaker(), Piston(), MeshGap(), MeshGapPast()]
