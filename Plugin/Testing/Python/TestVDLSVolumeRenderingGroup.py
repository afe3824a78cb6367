# SPDX-License-Identifier: BSD-3-Clause
"""ParaView's "Volume Rendering" controls for "VDLS Volume" (pvpython, builtin session).

Panel: the properties panel (pqProxyWidget) puts each property of a display in the last
property group that lists it and shows the property's widget when that group's decorators
and the property's own allow it. Checked here on the proxies, without Qt, by evaluating the
groups' GenericDecorator / CompositeDecorator hints as pqProxyWidget does, on a display made
before the plugin is loaded (ParaView's stock panel) and one made after:

- with "VDLS Volume", each property of ParaView's "Volume Rendering" and "Cropping
  Parameters" groups is shown exactly when it is shown with "Volume" (for each blend mode,
  cropping on and off), under the same group label and widget;
- the rest of the panel is that of "Volume" too (surface "Styling" hidden), but for the
  surface "Lighting" groups, left as ParaView has them (shown as for "Surface"), and
  MultiComponentsMapping (shown for "Volume" only, by its own decorator);
- for every other representation type ("Volume" included) the panel is ParaView's stock
  one, and the plugin adds no property besides its own five (no duplicated widget), which
  are shown only with "VDLS Volume" and come below the "Volume Rendering" group.

Mapper: blend mode, iso values, shading, scalar opacity unit distance, the crop box and the
slice plane set through Python (display.BlendMode = ..., display.Shade = 1) reach
vtkVDLSVolumeMapper and its volume property as they reach VTK's mapper with "Volume"; the
global-illumination settings reach the mapper, which warns that it does not draw them; and
the iso-surface picture of "VDLS Volume" is close to that of "Volume" and far from the
composite one; a state file saved and loaded brings the settings back.

usage: TestVDLSVolumeRenderingGroup.py <VDLS.so>
"""

import os

import vdls_plugin_testing as pt
import vdls_testing as t
from paraview import simple
from paraview.modules.vtkRemotingServerManager import vtkSMOrderedPropertyIterator

VOLUME_PSNR = 34.0  # iso-surface, shaded, cropped "VDLS Volume" against "Volume" (37.3 dB)
CHANGED_PSNR = 30.0  # iso-surface against composite: must differ by more than this
VDLS_GROUP = "VDLS Volume"
VDLS_PROPERTIES = ["LayersPerPass", "ImageSampleDistance", "TraversalOrder",
                   "PrecomputedGradients", "CompactGradients", "MaximumExtraVolumeBytesPerVoxel",
                   "MaximumTextureSize", "MaximumVolumeTextureBytes"]
VOLUME_GROUPS = ("Volume Rendering", "Cropping Parameters")
# Left as ParaView has them, so shown for "VDLS Volume" though ParaView hides them for
# "Volume": the surface lighting groups (different in 5.11 and 5.13; Ambient, Diffuse,
# Specular and SpecularPower shade the volume).
LIGHTING_GROUPS = ("Lighting", "Texturing")
# Shown for "Volume" by its own decorator (Representation "Volume", two- or four-component
# arrays): VDLS draws one component.
VOLUME_ONLY = {"MultiComponentsMapping"}

check = t.Checks()


# --- the panel's logic ---------------------------------------------------------------------

def effective_groups(smproxy):
    """{property name: vtkSMPropertyGroup}: the last group listing each property, as
    pqProxyWidget::createPropertyWidgets assigns them."""
    by_property = {}
    for i in range(smproxy.GetNumberOfPropertyGroups()):
        group = smproxy.GetPropertyGroup(i)
        for j in range(group.GetNumberOfProperties()):
            prop = group.GetProperty(j)
            if prop is not None:
                by_property[smproxy.GetPropertyName(prop)] = group
    return by_property


def decorators(hints):
    return [hints.GetNestedElement(i) for i in range(hints.GetNumberOfNestedElements())
            if hints.GetNestedElement(i).GetName() == "PropertyWidgetDecorator"] if hints else []


def decorator_allows(xml, values):
    """Visibility by one PropertyWidgetDecorator element (Generic or Composite), with the
    controlling properties' values taken from `values` (strings)."""
    kind = xml.GetAttribute("type")
    if kind == "GenericDecorator":
        if xml.GetAttribute("mode") != "visibility":
            return True
        name = xml.GetAttribute("property")
        if name not in values:
            return True  # pqGenericPropertyWidgetDecorator ignores an unknown property
        wanted = ([xml.GetAttribute("value")] if xml.GetAttribute("value") is not None
                  else xml.GetAttribute("values").split(" "))
        match = values[name] in wanted
        return match != (xml.GetAttribute("inverse") == "1")
    if kind == "CompositeDecorator":
        return expression_allows(xml.FindNestedElementByName("Expression"), values)
    return True


def expression_allows(expr, values):
    terms = []
    for i in range(expr.GetNumberOfNestedElements()):
        child = expr.GetNestedElement(i)
        if child.GetName() == "Expression":
            terms.append(expression_allows(child, values))
        elif child.GetName() == "PropertyWidgetDecorator":
            terms.append(decorator_allows(child, values))
    return all(terms) if expr.GetAttribute("type") == "and" else any(terms)


def panel(display, values):
    """{property: (group label, group widget)} of the properties the panel shows (advanced
    ones included) for the controlling `values`."""
    smproxy = display.SMProxy
    groups = effective_groups(smproxy)
    shown = {}
    for name in display.ListProperties():
        prop = smproxy.GetProperty(name)
        if prop.GetPanelVisibility() == "never" or prop.GetIsInternal():
            continue
        group = groups.get(name)
        hints = decorators(prop.GetHints()) + decorators(group.GetHints() if group else None)
        if all(decorator_allows(x, values) for x in hints):
            shown[name] = ((group.GetXMLLabel(), group.GetPanelWidget()) if group else None)
    return shown


def contexts(representation):
    """Controlling values to try: each blend mode, cropping off and on."""
    for blend in ("0", "5", "6"):
        for crop in ("0", "1"):
            yield dict(Representation=representation, BlendMode=blend, UseCropping=crop)


def describe(values):
    return "%s, BlendMode %s, UseCropping %s" % (
        values["Representation"], values["BlendMode"], values["UseCropping"])


# ParaView's stock panel: a display made before the plugin extends UniformGridRepresentation.
stock_source = simple.Wavelet(WholeExtent=pt.WAVELET_EXTENT)
stock_view = simple.CreateView("RenderView")
stock = simple.Show(stock_source, stock_view)
stock_types = list(stock.Representation.Available)
stock_properties = set(stock.ListProperties())
stock_groups = effective_groups(stock.SMProxy)
stock_volume_group = {name for name, group in stock_groups.items()
                      if group.GetXMLLabel() in VOLUME_GROUPS}
stock_lighting = {name for name, group in stock_groups.items()
                  if group.GetXMLLabel() in LIGHTING_GROUPS or group.GetName() in LIGHTING_GROUPS}
stock_panels = {describe(v): panel(stock, v) for r in stock_types for v in contexts(r)}
for proxy in (stock, stock_view, stock_source):
    simple.Delete(proxy)

pt.load_plugin(globals())
import vdls  # noqa: E402,F401

wavelet, view, display = pt.volume_scene("VDLS Volume", size=(300, 300))
types = list(display.Representation.Available)
print("representation types:", types)
check("VDLS Volume" in types and set(stock_types) <= set(types),
      "'VDLS Volume' added to the stock representation types")
check(len(stock_volume_group) >= 20,
      "ParaView's Volume Rendering and Cropping groups found (%d properties)"
      % len(stock_volume_group))
added = set(display.ListProperties()) - stock_properties
check(added == set(VDLS_PROPERTIES) and stock_properties <= set(display.ListProperties()),
      "the plugin adds only its own properties to the display: %s" % sorted(added))

for r in stock_types:
    same = all(panel(display, v) == stock_panels[describe(v)] for v in contexts(r))
    check(same, "%r: the stock panel" % r)

vdls_volume_shown = 0
for v in contexts("VDLS Volume"):
    got = panel(display, v)
    want = dict(stock_panels[describe(dict(v, Representation="Volume"))])
    want.update({p: (VDLS_GROUP, None) for p in VDLS_PROPERTIES})
    for p in VOLUME_ONLY:
        want.pop(p, None)
    surface = stock_panels[describe(dict(v, Representation="Surface"))]
    want.update({p: surface[p] for p in stock_lighting & set(surface)})
    extra = sorted(set(got) - set(want))
    missing = sorted(set(want) - set(got))
    moved = sorted(p for p in set(got) & set(want) if got[p] != want[p])
    check(not extra and not missing and not moved,
          "%s: the panel of 'Volume' plus the VDLS group (extra %s, missing %s, other group %s)"
          % (describe(v), extra, missing, moved))
    vdls_volume_shown = max(vdls_volume_shown, len(stock_volume_group & set(got)))
check(vdls_volume_shown >= 15, "'VDLS Volume' shows %d of ParaView's Volume Rendering controls"
      % vdls_volume_shown)

# Order: pqProxyWidget places groups in the order of their properties.
order = []
iterator = vtkSMOrderedPropertyIterator()
iterator.SetProxy(display.SMProxy)
iterator.Begin()
while not iterator.IsAtEnd():
    order.append(iterator.GetKey())
    iterator.Next()
last_volume = max(order.index(p) for p in stock_volume_group if p in order)
first_vdls = min(order.index(p) for p in VDLS_PROPERTIES)
check(last_volume < first_vdls, "the 'VDLS Volume' group comes below 'Volume Rendering'")


# --- the settings reach the mapper ---------------------------------------------------------

def active(display):
    rep = display.GetClientSideObject().GetActiveRepresentation()
    return rep, rep.GetActor().GetMapper(), rep.GetActor().GetProperty()


def mapper_settings(display):
    rep, mapper, prop = active(display)
    iso = prop.GetIsoSurfaceValues()
    plane = prop.GetSliceFunction()
    return dict(
        mapper=mapper.GetClassName(),
        BlendMode=mapper.GetBlendMode(),
        IsosurfaceValues=[iso.GetValue(i) for i in range(iso.GetNumberOfContours())],
        Shade=prop.GetShade(0),
        ScalarOpacityUnitDistance=round(prop.GetScalarOpacityUnitDistance(0), 6),
        Cropping=mapper.GetCropping(),
        CroppingRegionPlanes=[round(x, 6) for x in mapper.GetCroppingRegionPlanes()],
        SliceFunction=(plane.IsA("vtkPlane"), tuple(plane.GetOrigin()), tuple(plane.GetNormal()))
        if plane else None), plane




def picture(tag):
    path = os.path.join(pt.OUTPUT_DIR, "VolumeRenderingGroup.%s.png" % tag)
    return t.read_png(pt.screenshot(view, path, (300, 300)))


composite = picture("composite")
rep, mapper, prop = active(display)
messages = t.collect_messages(mapper, "WarningEvent")

display.BlendMode = "Isosurface"
display.IsosurfaceValues = [150.0, 220.0]
display.Shade = 1
display.ScalarOpacityUnitDistance = 2.5
display.UseCropping = 1
display.CroppingOrigin = [-20.0, -25.0, -31.0]
display.CroppingScale = [0.6, 0.7, 0.55]
display.SliceFunction.Origin = [1.0, 2.0, 3.0]
display.SliceFunction.Normal = [0.0, 1.0, 0.0]
display.GlobalIlluminationReach = 0.25
display.VolumetricScatteringBlending = 0.5
iso = picture("VDLSVolume")
got, got_plane = mapper_settings(display)
check(mapper.GetGlobalIlluminationReach() == 0.25 and
      mapper.GetVolumetricScatteringBlending() == 0.5,
      "GlobalIlluminationReach and VolumetricScatteringBlending reach vtkVDLSVolumeMapper")
check(any("GlobalIlluminationReach" in m for m in messages["WarningEvent"]),
      "the mapper warns that it does not draw global illumination")

display.SetRepresentationType("Volume")
volume = picture("Volume")
want, want_plane = mapper_settings(display)
print("VDLS Volume:", got)
print("Volume:     ", want)
check(got["mapper"] == "vtkVDLSVolumeMapper", "'VDLS Volume' is drawn by %s" % got["mapper"])
expected = dict(BlendMode=5, IsosurfaceValues=[150.0, 220.0], Shade=1,
                ScalarOpacityUnitDistance=2.5, Cropping=1,
                # ParaView's planes: origin + bounds (5.11; whole extent in 5.13, the same
                # for the wavelet's unit spacing) x scale.
                CroppingRegionPlanes=[round(o + b * s, 6) for o, b, s in zip(
                    [-20.0, -20.0, -25.0, -25.0, -31.0, -31.0], [-31, 32, -31, 32, -31, 32],
                    [0.6, 0.6, 0.7, 0.7, 0.55, 0.55])],
                SliceFunction=(1, (1.0, 2.0, 3.0), (0.0, 1.0, 0.0)))
for key, value in expected.items():
    check(got[key] == value == want[key],
          "%s reaches the VDLS mapper / its volume property as VTK's: %s (Volume: %s)"
          % (key, got[key], want[key]))
check(got_plane is want_plane, "the slice plane is the display's, as for 'Volume'")

p = t.psnr(iso, volume)
check(p >= VOLUME_PSNR, "iso-surface 'VDLS Volume' against 'Volume': %.2f dB (>= %.0f)"
      % (p, VOLUME_PSNR))
p = t.psnr(iso, composite)
check(p < CHANGED_PSNR, "the settings change the picture: %.2f dB from composite (< %.0f)"
      % (p, CHANGED_PSNR))

# A state file brings the settings back to a new "VDLS Volume" display.
display.SetRepresentationType("VDLS Volume")
state = os.path.join(pt.OUTPUT_DIR, "VolumeRenderingGroup.pvsm")
simple.SaveState(state)
for proxy in (display, view, wavelet):
    simple.Delete(proxy)
simple.LoadState(state)
view = simple.GetRenderViews()[0]
display = simple.GetDisplayProperties(list(simple.GetSources().values())[0], view)
simple.Render(view)
loaded, _ = mapper_settings(display)
print("from the state file:", loaded)
check(display.Representation == "VDLS Volume" and
      all(loaded[key] == value for key, value in expected.items()),
      "the settings come back from a state file")

check.finish("OK", fail_with=pt.fail)
