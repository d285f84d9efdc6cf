<!-- A one-body MJCF object for the pool fuzzer's mjcf entries (named "peg", with a free joint). -->
<mujoco model="peg">
  <worldbody>
    <body name="peg">
      <freejoint/>
      <geom type="cylinder" size="0.01 0.03" mass="0.02"/>
    </body>
  </worldbody>
</mujoco>
