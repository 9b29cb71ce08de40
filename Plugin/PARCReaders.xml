<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- ================================================================ PARC OpenVDB Reader -->
    <SourceProxy name="PARCOpenVDBReader" class="vtkPARCOpenVDBReader" label="PARC OpenVDB Reader">
      <Documentation short_help="A float or double scalar grid of an OpenVDB file as image data."
                     long_help="Reads one float or double grid of a .vdb file over its active bounding box; each rank reads only the extent it is asked for.">
        Reads a float or double scalar grid of an OpenVDB (.vdb) file as image data over the
        grid's active-voxel bounding box (index space; origin and spacing from the grid's
        axis-aligned transform). Only the requested extent is read and densified, so under MPI
        each rank holds only its piece. Inactive voxels get the value the tree gives them (the
        background, or an inactive tile's value).
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The .vdb file.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ScalarGridNamesInfo" command="GetScalarGridNames" information_only="1">
        <StringArrayHelper/>
      </StringVectorProperty>
      <StringVectorProperty name="GridName" command="SetGridName" number_of_elements="1" animateable="0">
        <StringListDomain name="list">
          <RequiredProperties>
            <Property name="ScalarGridNamesInfo" function="ArrayList"/>
          </RequiredProperties>
        </StringListDomain>
        <Documentation>The grid to read (default: the file's first float or double grid).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="BackgroundValue" command="GetBackgroundValue" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The grid's background value.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="ActiveVoxelCount" command="GetActiveVoxelCount" information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>The grid's number of active voxels.</Documentation>
      </IdTypeVectorProperty>
      <Hints>
        <ReaderFactory extensions="vdb" file_description="OpenVDB scalar grid (PARC)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
