"""Renders a gouge trajectory with ParaView: the XDMF that `gouge dem` writes beside its
H5MD file (run.trajectory_every), read by ParaView's XDMF reader (XDMFReader; ParaView 5.11's
Xdmf3 readers find no points in the hyperslab-per-frame layout), the grains drawn as
disks of their radius and coloured by their velocity along x, one frame (the last by default)
to a PNG.

Run with ParaView's Python: pvpython scripts/render_trajectory.py RUN-traj.xdmf OUT.png [FRAME]
(headless: under xvfb-run when there is no display). Debian's paraview and python3-paraview
provide pvpython; `scripts/setup.sh --viewer` installs them."""
import sys

from paraview import simple as pv


def render(xdmf, png, frame=-1, size=(1200, 600)):
    reader = pv.XDMFReader(FileNames=[xdmf])
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    time = times[frame]
    view = pv.CreateView("RenderView")
    view.ViewSize = list(size)
    view.ViewTime = time
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10 picks its background from the palette unless told
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 0
    display = pv.Show(reader, view)
    display.SetRepresentationType("Point Gaussian")
    display.ScaleByArray = 1
    display.SetScaleArray = ["POINTS", "radius"]
    display.UseScaleFunction = 0  # the radius itself, not mapped through a transfer function
    display.GaussianRadius = 1.0  # radius array x 1: disks of the grains' own size
    display.ShaderPreset = "Plain circle"
    pv.ColorBy(display, ("POINTS", "velocity", "X"))
    display.RescaleTransferFunctionToDataRange(True, False)
    display.SetScalarBarVisibility(view, True)
    lut = pv.GetColorTransferFunction("velocity")
    lut.ApplyPreset("Cool to Warm", True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "v_x"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    pv.Render(view)  # the first render places the camera; the layer is framed after it
    x0, x1, y0, y1, _, _ = reader.GetDataInformation().GetBounds()
    aspect = size[0] / size[1]
    # Half the height shown: the layer with a 10% margin, or its length in 80% of the width
    # (the colour bar takes the right-hand fifth).
    scale = 0.55 * max(y1 - y0, 1.25 * (x1 - x0) / aspect)
    centre = [0.5 * (x0 + x1) + 0.1 * 2.0 * scale * aspect, 0.5 * (y0 + y1)]
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.CameraPosition = [centre[0], centre[1], 100.0]
    view.CameraFocalPoint = [centre[0], centre[1], 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelScale = scale
    pv.Render(view)
    pv.SaveScreenshot(png, view, ImageResolution=list(size))
    return time, len(times)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: pvpython scripts/render_trajectory.py RUN-traj.xdmf OUT.png [FRAME]")
    frame = int(sys.argv[3]) if len(sys.argv) > 3 else -1
    t, n = render(sys.argv[1], sys.argv[2], frame)
    print(f"render_trajectory: frame at t = {t:g} of {n} written to {sys.argv[2]}")
