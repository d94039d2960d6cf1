"""Screenshot of a contact force network in ParaView, from the files fedem writes:
  OUT_DIR/network_<stage>.xdmf (-measure_network_at STAGE; network_<stage>_particles.xdmf beside it)
  OUT_DIR/contacts.xdmf        (the snapshot series; its last time, with particles.xdmf beside it)
Each contact is a tube between the centres of its two particles, its radius and colour growing
with the normal force; the particles are faint discs of their own radius behind it. The camera
looks along +y at the xz plane (a section of a plane-strain sample), parallel projection; only a
slab about the middle y plane is shown (--slab), since a deep sample's network seen whole is a
uniform tangle.

Usage: xvfb-run -a pvpython tools/network_screenshot.py XDMF PNG [--width 1600] [--slab M] [--no-particles]
(ParaView's offscreen rendering without X crashes on Debian's build: run it under xvfb-run.)
"""
import argparse
import os

from paraview.simple import (Clip, ColorBy, CellDatatoPointData, ExtractSurface, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, MaskPoints,
                             Render, ResetCamera, SaveScreenshot, Show, Tube, Xdmf3ReaderS, Xdmf3ReaderT)


def y_slab(source, y_lo, y_hi):
    """The cells of `source` between two planes y = y_lo and y = y_hi (whole cells: crinkle clip)."""
    lower = Clip(Input=source, ClipType="Plane", Crinkleclip=1, Invert=0)
    lower.ClipType.Origin = [0.0, y_lo, 0.0]
    lower.ClipType.Normal = [0.0, 1.0, 0.0]
    upper = Clip(Input=lower, ClipType="Plane", Crinkleclip=1, Invert=0)
    upper.ClipType.Origin = [0.0, y_hi, 0.0]
    upper.ClipType.Normal = [0.0, -1.0, 0.0]
    return upper


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("xdmf")
    ap.add_argument("png")
    ap.add_argument("--width", type=int, default=1600, help="image width (pixels); the height follows the data")
    ap.add_argument("--slab", type=float, default=None,
                    help="show the slab of this thickness (m) about the middle y plane; default: 8 mean "
                         "particle radii; 0: everything")
    ap.add_argument("--no-particles", action="store_true")
    a = ap.parse_args()
    base = os.path.basename(a.xdmf)
    series = base == "contacts.xdmf"
    particles_file = os.path.join(os.path.dirname(a.xdmf),
                                  "particles.xdmf" if series else base.replace(".xdmf", "_particles.xdmf"))
    reader = Xdmf3ReaderT if series else Xdmf3ReaderS

    contacts = reader(FileName=[a.xdmf])
    contacts.UpdatePipeline()
    time = None
    if series and contacts.TimestepValues:
        times = contacts.TimestepValues
        time = times[-1] if isinstance(times, (list, tuple)) else times
        contacts.UpdatePipeline(time)
    info = contacts.GetDataInformation()
    if info.GetNumberOfCells() == 0:
        raise SystemExit(f"{a.xdmf}: no contacts")
    lo, hi = info.GetBounds()[0::2], info.GetBounds()[1::2]
    extent = max(h - l for l, h in zip(lo, hi))
    fn_range = contacts.CellData["normal_force"].GetRange()
    particles = None
    r_mean = 0.005 * extent
    if not a.no_particles and os.path.exists(particles_file):
        particles = reader(FileName=[particles_file])
        particles.UpdatePipeline(time)
        r_range = particles.PointData["radius"].GetRange()
        r_mean = 0.5 * (r_range[0] + r_range[1])
    slab = 8 * r_mean if a.slab is None else a.slab
    yc = 0.5 * (lo[1] + hi[1])
    if slab > 0:
        contacts = y_slab(contacts, yc - 0.5 * slab, yc + 0.5 * slab)
        if particles is not None:
            # The particles' polyvertex grid has points but no cells, which Clip needs: one vertex
            # cell per point first.
            vertices = MaskPoints(Input=particles, OnRatio=1, MaximumNumberofPoints=2**31 - 1,
                                  GenerateVertices=1, SingleVertexPerCell=1, RandomSampling=0)
            particles = y_slab(vertices, yc - 0.5 * slab, yc + 0.5 * slab)

    width = a.width
    height = int(width * min(max((hi[2] - lo[2]) / max(hi[0] - lo[0], 1e-12), 0.3), 1.5)) + 120
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 1
    try:  # ParaView >= 5.10 draws the palette's background unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    if time is not None:
        view.ViewTime = time

    if particles is not None:
        shown = Show(particles, view)
        shown.SetRepresentationType("Point Gaussian")
        shown.ScaleByArray = 1
        shown.SetScaleArray = ["POINTS", "radius"]
        shown.ScaleTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
        shown.GaussianRadius = 1.0
        shown.ColorArrayName = ["POINTS", ""]
        shown.AmbientColor = shown.DiffuseColor = [0.6, 0.65, 0.75]
        shown.Opacity = 0.1

    # Tube needs poly data (the reader gives an unstructured grid) and point values (each line has
    # its own two points, so they take its cell's value).
    on_points = CellDatatoPointData(Input=ExtractSurface(Input=contacts))
    tubes = Tube(Input=on_points)
    tubes.Scalars = ["POINTS", "normal_force"]
    tubes.VaryRadius = "By Scalar"
    tubes.Radius = 0.06 * r_mean
    tubes.RadiusFactor = 8.0  # up to half a mean radius at the largest force
    tubes.NumberofSides = 8
    shown = Show(tubes, view)
    ColorBy(shown, ("POINTS", "normal_force"))
    lut = GetColorTransferFunction("normal_force")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.InvertTransferFunction()
    lut.RescaleTransferFunction(0.0, fn_range[1])
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "normal force (N)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]

    view.CameraParallelProjection = 1
    centre = [0.5 * (l + h) for l, h in zip(lo, hi)]
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0], centre[1] - 10 * extent, centre[2]]
    view.CameraViewUp = [0, 0, 1]
    ResetCamera(view)
    # Fit the xz extent of the data (ResetCamera fits its bounding sphere, leaving wide margins).
    xext, zext = hi[0] - lo[0], hi[2] - lo[2]
    view.CameraParallelScale = 0.5 * max(1.08 * zext, 1.25 * xext * height / width)  # room for the colour bar
    Render(view)
    SaveScreenshot(a.png, view, ImageResolution=[width, height])
    if slab > 0:
        print(f"slab {slab:.4g} m thick about y = {yc:.4g} m")
    print(f"{a.png}: {info.GetNumberOfCells()} contacts, normal force up to {fn_range[1]:.4g} N")


if __name__ == "__main__":
    main()
