<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's volume representation of image data with the hybrid-backed mapper. -->
    <RepresentationProxy name="HybridRayCastRepresentation"
                         class="vtkHybridImageVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>
        The Volume representation of image data, drawn by hybridvr's hybrid CPU/GPU ray casting
        (vtkHybridVolumeRayCastMapper). What the hybrid mapper cannot render (multi-component
        or cell data, masks, isosurfaces, 2D transfer functions, ...) is drawn by VTK's GPU
        mapper, with a warning saying why.
      </Documentation>
      <IntVectorProperty name="SlabSteps"
                         command="SetSlabSteps"
                         number_of_elements="1"
                         default_values="32"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="4096" />
        <Documentation>
          Samples every ray takes in the GPU slab pass before the CPU-predicted hole filling
          takes over (N of the hybrid algorithm).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TileSize"
                         command="SetTileSize"
                         number_of_elements="1"
                         default_values="64"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="8" max="4096" />
        <Documentation>
          Edge of the square image tiles in pixels: the CPU determines one tile's rays while
          the GPU renders the previous one.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AutoBalance"
                         command="SetAutoBalance"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Adapt SlabSteps from frame to frame to the measured frame time.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HolePrediction"
                         command="SetHolePrediction"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Predict on the CPU, while the GPU renders the slabs, which rays saturate, so that
          they get no hole-filling work. It never changes the image.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AdaptiveStages"
                         command="SetAdaptiveStages"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Decide per frame, from measured frame costs, whether the rays are split into slab and
          hole passes, and whether hole prediction, tiling and span trimming run; each stays
          only while it makes frames cheaper. Off: every stage that applies runs.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReconstructionFilter"
                         command="SetReconstructionFilter"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Automatic" />
          <Entry value="2" text="Fixed" />
        </EnumerationDomain>
        <Documentation>
          Show each pixel as a filter of the 3x3 rays around it (weights w, 1 - 2w, w per
          axis), which lowers the error of coarse sample distances, where it is mostly noise
          from pixel to pixel. Automatic: no filter up to two voxels, a weight growing to 0.25
          at 5 voxels; Fixed: ReconstructionFilterWeight.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ReconstructionFilterWeight"
                            command="SetReconstructionFilterWeight"
                            number_of_elements="1"
                            default_values="0.25"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.3333333" />
        <Documentation>
          The weight w of the Fixed reconstruction filter (1/3: a 3x3 box).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CPUCompositing"
                         command="SetCPUCompositing"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Automatic" />
          <Entry value="2" text="Always" />
        </EnumerationDomain>
        <Documentation>
          Composite the rays on the CPU instead of the GPU's slab pass, for frames whose rays
          are fewer than the pixels (a coarse ray grid while the view is turned) and take one
          pass. Automatic: while it measurably costs less; Always: wherever it applies.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="HybridFrameStatistics"
                            command="GetFrameStatisticsJSON"
                            information_only="1"
                            number_of_elements="1">
        <Documentation>
          The last frame's statistics on the first rendering process, as JSON: frame_ms,
          stages_ms, rays, hole_rays, gpu_samples, passes, ...; or the reason VTK's mapper
          drew it ("fallback").
        </Documentation>
      </StringVectorProperty>
      <!-- End of HybridRayCastRepresentation -->
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>
        Adds "Hybrid Ray Cast" to the representation types of image data.
      </Documentation>
      <RepresentationType subproxy="HybridRayCastRepresentation" text="Hybrid Ray Cast" />
      <SubProxy>
        <Proxy name="HybridRayCastRepresentation"
               proxygroup="representations"
               proxyname="HybridRayCastRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Hybrid Ray Cast">
            <Property name="SlabSteps" panel_visibility="advanced" />
            <Property name="TileSize" panel_visibility="advanced" />
            <Property name="AutoBalance" panel_visibility="advanced" />
            <Property name="HolePrediction" panel_visibility="advanced" />
            <Property name="AdaptiveStages" panel_visibility="advanced" />
            <Property name="ReconstructionFilter" panel_visibility="advanced" />
            <Property name="ReconstructionFilterWeight" panel_visibility="advanced" />
            <Property name="CPUCompositing" panel_visibility="advanced" />
            <Property name="HybridFrameStatistics" panel_visibility="never" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Hybrid Ray Cast" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
