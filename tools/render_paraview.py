#!/usr/bin/env pvbatch
"""Renders the free surface and Q-criterion iso-surfaces of a 3D snapshot to PNG (paper figs. 5-9).

    pvbatch tools/render_paraview.py RUN/snapshots/snapshots.xdmf OUT.png [--time T_SECONDS] [--q Q]

Needs ParaView's pvbatch (Debian's `paraview`); run with any other Python it says so and exits.
The particles are interpolated onto a grid (Gaussian kernel of radius 1.5 dr): the free surface
is the iso-surface at half the interior value of the particle mass, the vortical structures the
iso-surface Q = --q (default: 10% of the largest Q of the snapshot).
"""
import argparse
import sys

try:
    from paraview import simple as pv
except ImportError:
    print("render_paraview.py: ParaView (pvbatch) is not available; install Debian's `paraview` and run it with "
          "pvbatch. Nothing rendered.")
    sys.exit(0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("xdmf")
    ap.add_argument("png")
    ap.add_argument("--time", type=float, default=None, help="snapshot time in s (default: the last)")
    ap.add_argument("--q", type=float, default=None, help="Q of the vortex iso-surface (1/s^2)")
    args = ap.parse_args()
    reader = pv.Xdmf3ReaderS(FileName=[args.xdmf])
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    t = min(times, key=lambda x: abs(x - args.time)) if args.time is not None else times[-1]
    reader.UpdatePipeline(t)
    bounds = reader.GetDataInformation().GetBounds()
    n = reader.GetDataInformation().GetNumberOfPoints()
    size = [bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]]
    volume = max(size[0], 1e-12) * max(size[1], 1e-12) * max(size[2], 1e-12)
    dr = (volume / max(n, 1)) ** (1.0 / 3.0)
    interp = pv.PointVolumeInterpolator(Input=reader, Source="Bounded Volume")
    interp.Kernel = "GaussianKernel"
    interp.Kernel.Radius = 1.5 * dr
    interp.NullPointsStrategy = "Null Value"
    interp.Source.Resolution = [max(8, int(s / (0.5 * dr))) for s in size]
    interp.UpdatePipeline(t)
    mass_range = reader.PointData["mass"].GetRange()
    q_range = reader.PointData["Q"].GetRange()
    q = args.q if args.q is not None else 0.1 * max(q_range[1], 1e-12)
    surface = pv.Contour(Input=interp, ContourBy=["POINTS", "mass"], Isosurfaces=[0.5 * mass_range[1]])
    vortices = pv.Contour(Input=interp, ContourBy=["POINTS", "Q"], Isosurfaces=[q])
    view = pv.CreateView("RenderView")
    view.ViewSize = [1200, 800]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    s = pv.Show(surface, view)
    s.ColorArrayName = ["POINTS", ""]
    s.Opacity = 0.35
    s.DiffuseColor = [0.3, 0.5, 0.9]
    v = pv.Show(vortices, view)
    v.ColorArrayName = ["POINTS", ""]
    v.DiffuseColor = [0.9, 0.3, 0.2]
    o = pv.Show(pv.Outline(Input=reader), view)
    o.ColorArrayName = ["POINTS", ""]
    o.DiffuseColor = o.AmbientColor = [0, 0, 0]
    view.CameraPosition = [bounds[1] * 2.2, -size[1] * 2.5, bounds[5] * 2.0]
    view.CameraFocalPoint = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    view.ViewTime = t
    pv.SaveScreenshot(args.png, view, ImageResolution=[1200, 800])
    print(f"wrote {args.png}: t = {t:.5f} s, free surface and Q = {q:.4g} 1/s^2")


main()
