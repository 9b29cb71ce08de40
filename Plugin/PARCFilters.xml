<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <!-- ================================================================ PARC Cubes -->
    <SourceProxy name="PARCCubes" class="vtkPARCCubeFilter" label="PARC Cubes">
      <Documentation short_help="The non-empty PARC cubes of a volume."
                     long_help="Cuts the volume into 2^Level cubes per axis and keeps those whose sample range meets the visible set.">
        Cuts the image into axis-aligned cubes (2^Level per axis, or CubeSize cells each) and
        outputs the cubes whose [min, max] meets [LowThreshold, HighThreshold] or, with
        UseOpacityFunction, where the opacity function is above zero. Field data holds the
        per-slab cube counts that the Slab Balancer reads.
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
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point scalars to classify.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Level" command="SetLevel" number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="0" max="10"/>
        <Documentation>2^Level cubes along each axis (ignored when CubeSize is set).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CubeSize" command="SetCubeSize" number_of_elements="3" default_values="0 0 0"
                         panel_visibility="advanced">
        <Documentation>Cells per cube along x, y, z; 0 0 0 uses Level.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LowThreshold" command="SetLowThreshold" number_of_elements="1" default_values="0">
        <ArrayRangeDomain name="range" default_mode="min">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HighThreshold" command="SetHighThreshold" number_of_elements="1" default_values="1">
        <ArrayRangeDomain name="range" default_mode="max">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseOpacityFunction" command="SetUseOpacityFunction" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Classify with OpacityFunction (> 0) instead of the thresholds.</Documentation>
      </IntVectorProperty>
      <ProxyProperty name="OpacityFunction" command="SetOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>A scalar opacity transfer function (piecewise function).</Documentation>
      </ProxyProperty>
      <IntVectorProperty name="BoundaryFacesOnly" command="SetBoundaryFacesOnly" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Only emit faces not shared with another non-empty cube.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="PARC"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================= Slab Balancer -->
    <SourceProxy name="SlabBalancer" class="vtkSlabBalancer" label="Slab Balancer">
      <Documentation short_help="Balanced contiguous slab ranges per rank."
                     long_help="Assigns each piece a contiguous run of cube slabs, minimising the largest piece cost or the squared deviation.">
        Reads the per-slab cube counts of a PARC Cubes output and computes, for NumberOfPieces
        pieces, contiguous slab ranges: Naive (equal slab counts), MinMax (exact minimum of the
        largest piece cost) or MinSquaredDeviation (exact minimum of the squared deviation from
        the mean). Output: one table row per piece with its slab range, cost and image extent.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
      </InputProperty>
      <IntVectorProperty name="NumberOfPieces" command="SetNumberOfPieces" number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="1"/>
      </IntVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Naive"/>
          <Entry value="1" text="MinMax"/>
          <Entry value="2" text="MinSquaredDeviation"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="SlabAxis" command="SetSlabAxis" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="X"/>
          <Entry value="1" text="Y"/>
          <Entry value="2" text="Z"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="PARC"/>
        <View type="SpreadSheetView"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
