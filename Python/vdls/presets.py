# SPDX-License-Identifier: BSD-3-Clause
"""Transfer-function presets and the volume property built from them.

    color, opacity, absolute = presets.preset_functions("ct-bone", lo, hi)
    prop, (lo, hi) = presets.volume_property(image, "composite", preset="mr")

Presets (``PRESETS``):

* ``ct-head``: the project's CT-like table (skin, soft tissue, lesions, bone), placed at
  fixed fractions of the data's scalar range (relative; the default for composite and
  iso-surface, and what the phantom scenes use).
* ``ct-bone``, ``ct-soft-tissue``: absolute Hounsfield units, for CT data stored in HU
  (bone from about 150 HU; soft tissue from -160 to 240 HU).
* ``mr``: relative to the scalar range (an opacity ramp from 10 % of the range, warm
  grey colours).
* ``mr-brain``: relative, for a skull-stripped T1 brain such as the MNI152 template
  (`vdls.datasets`): the cortex opaque, pink-grey, shaded, white matter cream below it;
  CSF and the background (under 38 % of the range) transparent.
* ``grey-ramp``: relative, the paper's semi-transparent filter R = G = B = alpha = D over
  the whole range (the default for maximum, minimum, average and additive).
"""

import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty

from vdls.errors import InputError

PRESETS = ("ct-head", "ct-bone", "ct-soft-tissue", "mr", "mr-brain", "grey-ramp")


def ct_transfer_functions(lo=0.0, hi=255.0):
    """Colour and opacity for the CT-like phantom (skin, soft tissue, lesions, bone)."""
    def at(f):
        return lo + f * (hi - lo)
    color = vtkColorTransferFunction()
    for f, r, g, b in ((0.0, 0, 0, 0), (0.22, 0.55, 0.25, 0.15), (0.37, 0.9, 0.55, 0.45),
                       (0.65, 1.0, 0.85, 0.3), (0.82, 1.0, 1.0, 0.95), (1.0, 1.0, 1.0, 1.0)):
        color.AddRGBPoint(at(f), r, g, b)
    opacity = vtkPiecewiseFunction()
    for f, a in ((0.0, 0.0), (0.16, 0.0), (0.22, 0.05), (0.35, 0.0), (0.59, 0.0), (0.65, 0.5),
                 (0.78, 0.15), (0.82, 0.3), (1.0, 0.3)):
        opacity.AddPoint(at(f), a)
    return color, opacity


def grey_ramp(lo, hi):
    """R = G = B = alpha, from 0 at `lo` to 1 at `hi` (the paper's semi-transparent filter)."""
    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0, 0, 0)
    color.AddRGBPoint(hi, 1, 1, 1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    return color, opacity


def preset_functions(name, lo, hi):
    """Colour and opacity transfer functions of preset `name` for data range [lo, hi].

    Returns (color, opacity, absolute): `absolute` is the [a, b] interval in data units
    where the preset is opaque when it is defined in absolute units, else None. An unknown
    name is an InputError.
    """
    color = vtkColorTransferFunction()
    opacity = vtkPiecewiseFunction()

    def at(f):
        return lo + f * (hi - lo)

    if name == "ct-head":
        color, opacity = ct_transfer_functions(lo, hi)
        return color, opacity, None
    if name == "grey-ramp":
        return grey_ramp(lo, hi) + (None,)
    if name == "mr":
        for f, r, g, b in ((0.0, 0, 0, 0), (0.1, 0.25, 0.2, 0.18), (0.4, 0.75, 0.65, 0.55),
                           (1.0, 1.0, 0.97, 0.92)):
            color.AddRGBPoint(at(f), r, g, b)
        for f, a in ((0.0, 0.0), (0.1, 0.0), (0.5, 0.25), (1.0, 0.6)):
            opacity.AddPoint(at(f), a)
        return color, opacity, None
    if name == "mr-brain":
        # T1, 8-bit MNI152: CSF below ~90, grey matter ~130-175, white matter ~200-230.
        for f, r, g, b in ((0.0, 0, 0, 0), (0.35, 0.45, 0.25, 0.22), (0.55, 0.78, 0.55, 0.5),
                           (0.68, 0.88, 0.7, 0.62), (0.8, 0.97, 0.93, 0.85), (1.0, 1, 1, 0.97)):
            color.AddRGBPoint(at(f), r, g, b)
        for f, a in ((0.0, 0.0), (0.38, 0.0), (0.55, 0.5), (0.7, 0.8), (1.0, 0.9)):
            opacity.AddPoint(at(f), a)
        return color, opacity, None
    if name == "ct-bone":
        # Hounsfield units: air and fat transparent, bone from about 150 HU.
        for v, r, g, b in ((-1024, 0, 0, 0), (-16, 0.73, 0.25, 0.30), (150, 0.85, 0.6, 0.45),
                           (641, 0.91, 0.82, 0.55), (3071, 1, 1, 1)):
            color.AddRGBPoint(v, r, g, b)
        for v, a in ((-1024, 0.0), (150, 0.0), (641, 0.72), (3071, 0.71)):
            opacity.AddPoint(v, a)
        return color, opacity, (150.0, 3071.0)
    if name == "ct-soft-tissue":
        # Hounsfield units: fat, muscle and organs between -160 and 240 HU.
        for v, r, g, b in ((-1024, 0, 0, 0), (-160, 0.55, 0.25, 0.15), (40, 0.88, 0.6, 0.5),
                           (240, 1.0, 0.94, 0.85), (3071, 1, 1, 1)):
            color.AddRGBPoint(v, r, g, b)
        for v, a in ((-1024, 0.0), (-160, 0.0), (-100, 0.05), (40, 0.25), (240, 0.6),
                     (3071, 0.6)):
            opacity.AddPoint(v, a)
        return color, opacity, (-160.0, 3071.0)
    raise InputError("unknown preset %r (presets: %s)" % (name, ", ".join(PRESETS)))


def default_preset(blend):
    """The preset of a blend mode when none is given: ct-head for composite and
    iso-surface, grey-ramp for the others."""
    return "ct-head" if blend in ("composite", "isosurface") else "grey-ramp"


# The colour of each independent component when no preset is given (fluorescence-like).
CHANNEL_COLORS = ((1.0, 0.3, 0.2), (0.3, 1.0, 0.35), (0.35, 0.5, 1.0), (1.0, 0.95, 0.4))


def channel_functions(c, lo, hi):
    """Component `c`'s own colour ramp, its opacity rising from 10 % of [lo, hi]."""
    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.0, 0.0, 0.0)
    color.AddRGBPoint(hi, *CHANNEL_COLORS[c % len(CHANNEL_COLORS)])
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(lo + 0.1 * (hi - lo), 0.0)
    opacity.AddPoint(hi, 0.6)
    return color, opacity


def components_property(scalars, mode, blend, preset=None, window=None, shade=True):
    """The volume property of a 2-4 component array `scalars`: `mode` "independent" (each
    component over its own range, with `preset`'s functions, or the `window` ramp, or by
    default its own colour ramp, CHANNEL_COLORS), "la" (2 components: the colours of
    `preset` on the first, its opacity on the second) or "rgba" (4 components: colour direct,
    `preset`'s opacity, default a ramp, on the fourth). Returns (property, (lo, hi)): the
    first component's range."""
    n = scalars.GetNumberOfComponents()
    if mode == "la" and n != 2 or mode == "rgba" and n != 4:
        raise InputError("--rgba needs 4 components (RGBA) or 2 (luminance, alpha); the "
                         "scalars have %d" % n)
    prop = vtkVolumeProperty()
    prop.SetIndependentComponents(mode == "independent")
    prop.SetInterpolationTypeToLinear()
    prop.SetShade(1 if shade else 0)

    def functions(c):
        lo, hi = scalars.GetRange(c)
        hi = hi if hi > lo else lo + 1.0
        if window is not None:
            return grey_ramp(*window)
        if preset is None and mode != "la":
            return channel_functions(c, lo, hi) if mode == "independent" else grey_ramp(lo, hi)
        return preset_functions(preset or default_preset(blend), lo, hi)[:2]

    if mode == "independent":
        for c in range(n):
            color, opacity = functions(c)
            prop.SetColor(c, color)
            prop.SetScalarOpacity(c, opacity)
    else:
        prop.SetColor(0, functions(0)[0])
        prop.SetScalarOpacity(0, functions(n - 1)[1])
    lo, hi = scalars.GetRange(0)
    return prop, (lo, hi)


def volume_property(image, blend, preset=None, window=None, shade=True, iso=None,
                    prog="vdls", scalars=None):
    """The volume property of `image` for `blend`: preset `preset` (None: `default_preset`)
    or a grey ramp over `window` = (lo, hi) in data units, linear interpolation, shading,
    and for iso-surfaces the value `iso` (default 60 % of the scalar range). Without a
    preset an iso-surface is opaque and takes its colour from the table. A preset in
    Hounsfield units that misses the data range gives a warning on stderr (prefixed
    `prog`). `scalars`: the array drawn (default the point scalars). Returns (property,
    (lo, hi)): the data range used."""
    scalars = scalars if scalars is not None else image.GetPointData().GetScalars()
    lo, hi = scalars.GetRange()
    if hi <= lo:
        hi = lo + 1.0
    if window is not None:
        wlo, whi = window
        if whi <= wlo:
            raise InputError("--window LO HI needs LO < HI (got %g %g)" % (wlo, whi))
        color, opacity = grey_ramp(wlo, whi)
    else:
        name = preset if preset is not None else default_preset(blend)
        color, opacity, absolute = preset_functions(name, lo, hi)
        if blend == "isosurface" and preset is None:
            # The surface takes its colour from the table, and is opaque.
            opacity = vtkPiecewiseFunction()
            opacity.AddPoint(lo, 1.0)
            opacity.AddPoint(hi, 1.0)
        if absolute is not None and (hi < absolute[0] or lo > absolute[1]):
            sys.stderr.write("%s: warning: preset %s is in Hounsfield units [%g, %g] but "
                             "the data range is [%g, %g]; the picture may be empty\n"
                             % (prog, name, absolute[0], absolute[1], lo, hi))
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.SetShade(1 if shade else 0)
    if blend == "isosurface":
        prop.GetIsoSurfaceValues().SetValue(0, iso if iso is not None else lo + 0.6 * (hi - lo))
    return prop, (lo, hi)
