<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ======================================================== PARC Ray Cast -->
    <RepresentationProxy name="PARCVolumeRepresentation"
                         class="vtkPARCVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation short_help="Volume rendering of image data with PARC empty-space skipping.">
        ParaView's Volume representation of image data with vtkParallelRayCastMapper: the
        colour and opacity maps, shading and scalar opacity unit distance of the Volume
        representation, plus the PARC lattice level, empty-space skipping, sample distance,
        early ray termination and, under MPI, how the ranks share the volume.
      </Documentation>
      <IntVectorProperty name="PARCLevel" label="PARC Level" command="SetPARCLevel"
                         number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1" max="12"/>
        <Documentation>PARC lattice level: 2^Level cubes along each axis; -1 picks cubes of
        about 4 cells along the longest axis.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SkipEmptySpace" label="Skip Empty Space" command="SetSkipEmptySpace"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Skip the cubes no visible value reaches (never changes the picture).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PARCSampleDistance" label="Sample Distance" command="SetSampleDistance"
                            number_of_elements="1" default_values="-1">
        <Documentation>Distance between samples along a ray, in world units; 0 or less: half the
        smallest voxel spacing.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="EarlyRayTermination" label="Early Ray Termination"
                         command="SetEarlyRayTermination" number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Stop a ray once its opacity reaches 0.999 (drops at most 1/1000 per channel).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ParallelMode" label="Parallel Mode" command="SetParallelMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="PARC Slabs"/>
          <Entry value="1" text="ParaView Pieces"/>
        </EnumerationDomain>
        <Documentation>Under MPI: PARC Slabs reads each rank's balanced slab straight from the
        upstream (which must honour extent requests, e.g. a reader; otherwise every rank stops
        with an error) and composites the ranks itself; ParaView Pieces renders the piece
        ParaView delivered to each rank and lets ParaView's ordered compositing blend them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PartitionMethod" label="Partition Method" command="SetPartitionMethod"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Naive"/>
          <Entry value="1" text="MinMax"/>
          <Entry value="2" text="MinSquaredDeviation"/>
        </EnumerationDomain>
        <Documentation>PARC Slabs: how slabs are balanced over the ranks from the non-empty cube
        counts (Naive: equal slab counts).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompositeMethod" label="Composite Method" command="SetCompositeMethod"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="BinarySwap"/>
          <Entry value="1" text="DirectSend"/>
          <Entry value="2" text="Pipeline"/>
        </EnumerationDomain>
        <Documentation>PARC Slabs: how the ranks' images are composited in visibility order.</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>Adds "PARC Ray Cast" to the representations of image data.</Documentation>
      <RepresentationType subproxy="PARCVolumeRepresentation" text="PARC Ray Cast"/>
      <SubProxy>
        <Proxy name="PARCVolumeRepresentation"
               proxygroup="representations" proxyname="PARCVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="PARC Ray Casting">
            <Property name="PARCLevel"/>
            <Property name="SkipEmptySpace"/>
            <Property name="PARCSampleDistance"/>
            <Property name="EarlyRayTermination"/>
            <Property name="ParallelMode"/>
            <Property name="PartitionMethod"/>
            <Property name="CompositeMethod"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="PARC Ray Cast"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <!-- ================================================== PARC EXR writer -->
    <WriterProxy name="PARCEXRWriter" class="vtkPARCEXRWriter" label="PARC OpenEXR float image">
      <Documentation short_help="Writes a float RGBA (+ depth) image as OpenEXR.">
        Writes a 2D image whose point data holds a 4-component float "RGBA" array
        (premultiplied) and optionally a 1-component "Depth" array as a 32-bit float OpenEXR
        file (channels R, G, B, A, Z), e.g. the float render of PARC Ray Cast.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The file to write.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ColorArrayName" command="SetColorArrayName" number_of_elements="1"
                            default_values="RGBA">
        <Documentation>The 4-component float point array with premultiplied RGBA.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="DepthArrayName" command="SetDepthArrayName" number_of_elements="1"
                            default_values="Depth">
        <Documentation>The 1-component point array written as channel Z (optional).</Documentation>
      </StringVectorProperty>
      <Hints>
        <Property name="Input" show="0"/>
        <Property name="FileName" show="0"/>
        <WriterFactory extensions="exr" file_description="PARC float RGBA+Z OpenEXR"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
