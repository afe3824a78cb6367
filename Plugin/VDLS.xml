<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HomoRegions" class="vtkPHomoRegionFilter" label="Homo-Region Boxes">
      <Documentation
        short_help="Bounding boxes of the homo-regions of a scalar volume."
        long_help="Sorts voxels into value buckets and finds the face-connected regions of one bucket (homo-regions), emitting each region's bounding box, for space leaping and inspection.">
        Sorts voxels into buckets (the value itself for 8-bit data, otherwise equal
        intervals over the finite scalar range of the whole volume) and finds the maximal
        face-connected regions of one bucket. Emits each region's bounding box as geometry
        (cell data RegionId) with field data RegionExtent, RegionBounds, RegionBucket,
        RegionVoxelCount and RegionValueRange, one tuple per region. In parallel (pvserver
        or pvbatch with MPI) each rank labels only its piece, the scalar range is reduced
        over all ranks, and the regions that cross pieces are merged on rank 0, which
        outputs exactly the regions of a serial run (in the same order); the other ranks
        output empty field data and no boxes.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>
          The image to analyse: its active point scalars, one component, any integer or
          floating-point type (NaN and infinite voxels belong to no region).
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="OutputMode" command="SetOutputMode" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Regions"/>
          <Entry value="1" text="Buckets"/>
        </EnumerationDomain>
        <Documentation>
          Regions: one box and one field-data tuple per homo-region. Buckets: one per
          non-empty bucket, the bounding box of the union of its regions (the paper's
          per-iso-value boxes), with their summed voxel count and joint value range.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfBuckets" command="SetNumberOfBuckets"
        number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>
          Number of equal-width buckets over the scalar range (or BucketRange) for data
          that is not 8-bit integer; 8-bit data uses one bucket per value unless
          UseBucketRange is on. Fewer buckets give fewer, larger regions.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseBucketRange" command="SetUseBucketRange"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Bucket over BucketRange instead of the finite scalar range of the whole volume
          (for all data types, 8-bit included); values outside it go to the end buckets.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BucketRange" command="SetBucketRange"
        number_of_elements="2" default_values="0 1">
        <Documentation>
          The value range [low, high] the NumberOfBuckets buckets span when UseBucketRange
          is on (low must not exceed high).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GenerateGeometry" command="SetGenerateGeometry"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          Emit the boxes as geometry (six quads per box, cell data RegionId). The field
          data always lists every region.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateFieldData" command="SetGenerateFieldData"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>
          Emit the per-region field data arrays (RegionExtent, RegionBounds, RegionBucket,
          RegionVoxelCount, RegionValueRange). Off keeps only the boxes, for very noisy
          data.
        </Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MinimumGeometryVoxelCount"
        command="SetMinimumGeometryVoxelCount" number_of_elements="1" default_values="1">
        <Documentation>
          Draw boxes only for regions of at least this many voxels, so that noise does not
          bury the large regions (field data still lists every region).
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="MaximumNumberOfGeometryBoxes"
        command="SetMaximumNumberOfGeometryBoxes" number_of_elements="1"
        default_values="100000">
        <Documentation>
          At most this many boxes of geometry, the regions with most voxels first (0: no
          limit); a warning says when boxes were left out.
        </Documentation>
      </IdTypeVectorProperty>
      <Hints>
        <ShowInMenu category="VDLS"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="representations">
    <RepresentationProxy name="VDLSVolumeRepresentation"
      class="vtkVDLSVolumeRepresentation"
      processes="client|renderserver|dataserver"
      base_proxygroup="representations"
      base_proxyname="UniformGridVolumeRepresentation">
      <Documentation
        short_help="Volume rendering of image data by View Dependent Layer Sampling.">
        ParaView's image volume representation (the one "Volume" uses) drawn by
        vtkVDLSVolumeMapper instead of VTK's GPU ray caster: same colour map, opacity map,
        scalar opacity unit distance, shading and blend mode, and in parallel each rank
        renders its piece and the view composites them in visibility order.
      </Documentation>
      <IntVectorProperty name="LayersPerPass" command="SetLayersPerPass"
        number_of_elements="1" default_values="128" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="4096"/>
        <Documentation>
          Layers of samples evaluated by one layer pass of vtkVDLSVolumeMapper (segmented
          ray traversal). Fewer layers per pass mean more passes; the picture is the same.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ImageSampleDistance" command="SetImageSampleDistance"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.25" max="16"/>
        <Documentation>
          Pixels per ray along each image axis: 1 casts one ray per pixel, 2 a quarter of the
          rays (upsampled bilinearly), for faster interaction on large views.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TraversalOrder" command="SetTraversalOrder"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Front to back"/>
          <Entry value="1" text="Back to front"/>
        </EnumerationDomain>
        <Documentation>
          Order in which the composite layer passes fold into the image: front to back
          ("under" blending) or back to front ("over"); the picture is the same up to
          rounding.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PrecomputedGradients" command="SetPrecomputedGradients"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>
          Shaded composite: value and gradient of the visible bricks in one texture, one
          read per sample instead of seven (same gradient). Off: gradients on the fly and
          only the plain volume texture.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompactGradients" command="SetCompactGradients"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>
          Precomputed gradients quantised on per-brick scales (on): 4 bytes per stored
          voxel for 8-bit data, 6 for others; or exact (off): 8 and 16 bytes.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumExtraVolumeBytesPerVoxel"
        command="SetMaximumExtraVolumeBytesPerVoxel" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          Memory against speed: the most bytes of volume texture per voxel beyond the plain
          volume texture (VTK's own 1, 2 or 4) that the gradient atlas may take; where it
          does not fit, gradients are computed on the fly (the same picture, slower).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumTextureSize" command="SetMaximumTextureSize"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>
          The most texels per axis of a volume texture (0: the context's
          GL_MAX_3D_TEXTURE_SIZE); a volume longer than this on an axis is drawn by
          partitions, the same picture.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumVolumeTextureBytes"
        command="SetMaximumVolumeTextureBytes" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          The volume texture's memory budget in bytes (0: MaxMemoryFraction of the video
          memory the context reports, none on Mesa); over it the partitions share one
          texture, uploaded partition by partition every frame (slower, within the budget).
        </Documentation>
      </DoubleVectorProperty>
      <!-- ParaView's SliceFunction without its proxy-list domain: the display's SliceFunction
           (the "Volume" subproxy's) reaches this subproxy through ShareProperties, and a
           proxy property with a proxy-list domain on both sides is copied as a copy of the
           source's plane into this side's own list (which nobody fills: no plane, and
           later edits of the display's plane would not follow). Without the domain this
           side takes the display's plane itself, as the volume property of "Volume" does. -->
      <ProxyProperty name="SliceFunction" command="SetSliceFunction" override="1">
        <ProxyGroupDomain name="groups">
          <Group name="implicit_functions"/>
        </ProxyGroupDomain>
        <Documentation>
          The slice plane of the slice blend mode, set on the volume property (where
          vtkGPUVolumeRayCastMapper and vtkVDLSVolumeMapper read it): the display's
          SliceFunction, shared with "Volume".
        </Documentation>
      </ProxyProperty>
      <!-- End of VDLSVolumeRepresentation -->
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>
        Adds "VDLS Volume" to the representation types of image data.
      </Documentation>
      <RepresentationType subproxy="VDLSVolumeRepresentation" text="VDLS Volume"/>
      <SubProxy>
        <Proxy name="VDLSVolumeRepresentation" proxygroup="representations"
          proxyname="VDLSVolumeRepresentation"/>
        <!-- Colour map, opacity map, array, shading, blend mode...: the "Volume" ones. -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="VDLS Volume">
            <Property name="LayersPerPass"/>
            <Property name="ImageSampleDistance"/>
            <Property name="TraversalOrder"/>
            <Property name="PrecomputedGradients"/>
            <Property name="CompactGradients"/>
            <Property name="MaximumExtraVolumeBytesPerVoxel"/>
            <Property name="MaximumTextureSize"/>
            <Property name="MaximumVolumeTextureBytes"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="VDLS Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
      <!-- ParaView's "Styling" group (PVRepresentationBase) and its "Volume Rendering" and
           "Cropping Parameters" groups (UniformGridRepresentation), the same in ParaView 5.11
           and 5.13, with "VDLS Volume" treated as "Volume": surface styling hidden, the
           volume controls shown. The properties are ParaView's own (the volume ones exposed
           from its VolumeRepresentation subproxy, which shares them with the VDLS one
           above), so Python and state files keep display.BlendMode, display.Shade, ... for
           both representations; no property is added. The panel (pqProxyWidget) puts each
           property in the last group that lists it: these groups take the place of
           ParaView's for every representation type, so each control keeps one widget.
           "Lighting" (and 5.13's "Texturing") is left as ParaView has it, shown for "VDLS
           Volume": it differs between 5.11 and 5.13, and its Ambient, Diffuse, Specular and
           SpecularPower shade the volume. -->
      <PropertyGroup label="Styling">
        <Property name="Opacity"/>
        <Property name="PointSize"/>
        <Property name="LineWidth"/>
        <Property name="RenderLinesAsTubes"/>
        <Property name="RenderPointsAsSpheres"/>
        <Hints>
          <!-- Surface styling: hidden for the volumes. -->
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="and">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Volume" inverse="1"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="VDLS Volume" inverse="1"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Volume Rendering">
        <Property name="ScalarOpacityUnitDistance"/>
        <Property name="ScalarOpacityFunction"/>
        <Property name="TransferFunction2D"/>
        <Property name="UseSeparateOpacityArray"/>
        <Property name="OpacityArrayName"/>
        <Property name="OpacityComponent"/>
        <Property name="UseTransfer2D"/>
        <Property name="UseGradientForTransfer2D"/>
        <Property name="ColorArray2Name"/>
        <Property name="ColorArray2Component"/>
        <Property name="VolumeRenderingMode"/>
        <Property name="Shade"/>
        <Property name="GlobalIlluminationReach"/>
        <Property name="VolumetricScatteringBlending"/>
        <Property name="VolumeAnisotropy"/>
        <Property name="InterpolationType"/>
        <Property name="BlendMode"/>
        <Property name="IsosurfaceValues"/>
        <Property name="SliceFunction"/>
        <Property name="UseCropping"/>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Volume"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="NVIDIA IndeX"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="VDLS Volume"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Cropping Parameters" panel_widget="InteractiveBox">
        <Property function="Position" name="CroppingOrigin"/>
        <Property function="Scale" name="CroppingScale"/>
        <Property function="Input" name="DummyInput"/>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="and">
              <Expression type="or">
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="Volume"/>
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="NVIDIA IndeX"/>
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="VDLS Volume"/>
              </Expression>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="UseCropping" value="1"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </PropertyGroup>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
