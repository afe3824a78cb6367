<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HomoRegions" class="vtkHomoRegionFilter" label="Homo-Region Boxes">
      <Documentation
        short_help="Bounding boxes of the homo-regions of a scalar volume."
        long_help="Sorts voxels into value buckets and finds the face-connected regions of one bucket (homo-regions), emitting each region's bounding box, for space leaping and inspection.">
        Sorts voxels into buckets (the value itself for 8-bit data, otherwise equal
        intervals over the scalar range) and finds the maximal face-connected regions of one
        bucket. Emits each region's bounding box as geometry with field data RegionExtent,
        RegionBounds, RegionBucket, RegionVoxelCount and RegionValueRange.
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
        <Documentation>A one-component image (point scalars).</Documentation>
      </InputProperty>
      <IntVectorProperty name="OutputMode" command="SetOutputMode" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Regions"/>
          <Entry value="1" text="Buckets"/>
        </EnumerationDomain>
        <Documentation>One box per homo-region, or one per bucket (the union of its regions).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfBuckets" command="SetNumberOfBuckets"
        number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>Buckets for data that is not 8-bit integer.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseBucketRange" command="SetUseBucketRange"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Bucket over BucketRange instead of the data range.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BucketRange" command="SetBucketRange"
        number_of_elements="2" default_values="0 1">
        <Documentation>The value range the buckets span when UseBucketRange is on.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GenerateGeometry" command="SetGenerateGeometry"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Emit box geometry (field data is always produced).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MinimumGeometryVoxelCount"
        command="SetMinimumGeometryVoxelCount" number_of_elements="1" default_values="1">
        <Documentation>Geometry only for regions of at least this many voxels.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="MaximumNumberOfGeometryBoxes"
        command="SetMaximumNumberOfGeometryBoxes" number_of_elements="1"
        default_values="100000">
        <Documentation>At most this many boxes of geometry, largest regions first (0: no limit).</Documentation>
      </IdTypeVectorProperty>
      <Hints>
        <ShowInMenu category="VDLS"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
