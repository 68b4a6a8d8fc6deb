<mujoco model="office_15">
  <compiler angle="radian"/>

  <option timestep="0.004" integrator="implicitfast"/>

  <visual>
    <quality shadowsize="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45"/>
  </visual>

  <default>
    <default class="wall">
      <geom material="wall"/>
    </default>
    <default class="furniture"/>
    <default class="floor"/>
    <default class="semantic">
      <site group="5"/>
    </default>
  </default>

  <asset>
    <material name="wall" rgba="0.82 0.8 0.76 1"/>
    <material name="floor" rgba="0.42 0.42 0.44 1"/>
    <material name="desk" rgba="0.55 0.5 0.44 1"/>
    <material name="cabinet" rgba="0.6 0.62 0.65 1"/>
  </asset>

  <worldbody>
    <geom name="floor" class="floor" size="13.65 6.15 0.1" pos="12.65 5.15 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="12.7 0.05 0.6" pos="12.65 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="1.91 0.05 0.6" pos="1.86 4.4 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.175 0.05 0.6" pos="5.945 4.4 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="2.48 0.05 0.6" pos="10.6 4.4 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="0.92 0.05 0.6" pos="15 4.4 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.92 0.05 0.6" pos="18.84 4.4 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="1.795 0.05 0.6" pos="23.555 4.4 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="1.35 0.05 0.6" pos="1.3 6.7 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="2.085 0.05 0.6" pos="5.735 6.7 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="1.72 0.05 0.6" pos="10.54 6.7 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.8 0.05 0.6" pos="14.06 6.7 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="1.53 0.05 0.6" pos="17.39 6.7 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="1.39 0.05 0.6" pos="21.31 6.7 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="0.825 0.05 0.6" pos="24.525 6.7 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="12.7 0.05 0.6" pos="12.65 10.3 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="0.05 5.2 0.6" pos="0 5.15 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="0.05 1.85 0.6" pos="4.3 8.5 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="0.05 2.25 0.6" pos="5.5 2.2 0.6" type="box"/>
    <geom name="wall/018" class="wall" size="0.05 1.825 0.6" pos="9.6 8.525 0.6" type="box"/>
    <geom name="wall/019" class="wall" size="0.05 2.25 0.6" pos="11.1 2.2 0.6" type="box"/>
    <geom name="wall/020" class="wall" size="0.05 1.825 0.6" pos="14.1 8.525 0.6" type="box"/>
    <geom name="wall/021" class="wall" size="0.05 2.25 0.6" pos="14.9 2.2 0.6" type="box"/>
    <geom name="wall/022" class="wall" size="0.05 1.825 0.6" pos="17.5 8.525 0.6" type="box"/>
    <geom name="wall/023" class="wall" size="0.05 2.25 0.6" pos="19.4 2.2 0.6" type="box"/>
    <geom name="wall/024" class="wall" size="0.05 1.85 0.6" pos="21.5 8.5 0.6" type="box"/>
    <geom name="wall/025" class="wall" size="0.05 5.2 0.6" pos="25.3 5.15 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="1.7 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_04" class="furniture" size="0.25 0.45 0.55" pos="19.05 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="20.94 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_05" class="furniture" size="0.25 0.45 0.55" pos="19.75 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="1.72 9.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_09" class="furniture" size="0.7 0.35 0.375" pos="15.03 9.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_11" class="furniture" size="0.7 0.35 0.375" pos="22.74 9.85 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="2.75 2.2 0.005" pos="2.75 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.8 2.2 0.005" pos="8.3 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="1.9 2.2 0.005" pos="13 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.25 2.2 0.005" pos="17.15 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="2.95 2.2 0.005" pos="22.35 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="2.15 1.8 0.005" pos="2.15 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="2.65 1.8 0.005" pos="6.95 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_08" class="semantic" size="2.25 1.8 0.005" pos="11.85 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_09" class="semantic" size="1.7 1.8 0.005" pos="15.8 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_10" class="semantic" size="2 1.8 0.005" pos="19.5 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_11" class="semantic" size="1.9 1.8 0.005" pos="23.4 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="4.8 1.15 0.005" pos="4.8 5.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="2.25 1.15 0.005" pos="11.85 5.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="1.7 1.15 0.005" pos="15.8 5.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04" class="semantic" size="3.9 1.15 0.005" pos="21.4 5.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="12.65 5.15 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.097544"/>
    <numeric name="prior/room_02" size="1" data="0.06146"/>
    <numeric name="prior/room_03" size="1" data="0.069298"/>
    <numeric name="prior/room_04" size="1" data="0.091225"/>
    <numeric name="prior/room_05" size="1" data="0.111924"/>
    <numeric name="prior/room_06" size="1" data="0.117611"/>
    <numeric name="prior/room_07" size="1" data="0.096681"/>
    <numeric name="prior/room_08" size="1" data="0.147463"/>
    <numeric name="prior/room_09" size="1" data="0.056447"/>
    <numeric name="prior/room_10" size="1" data="0.063223"/>
    <numeric name="prior/room_11" size="1" data="0.05094"/>
    <numeric name="prior/corridor_01" size="1" data="0.01373"/>
    <numeric name="prior/corridor_02" size="1" data="0.006436"/>
    <numeric name="prior/corridor_03" size="1" data="0.004863"/>
    <numeric name="prior/corridor_04" size="1" data="0.011155"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "office", "room_02": "kitchen", "room_03": "kitchen", "room_04": "meeting", "room_05": "office", "room_06": "lab", "room_07": "office", "room_08": "lab", "room_09": "office", "room_10": "office", "room_11": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 15, "seed": 15, "version": 1}]]></text>
  </custom>
</mujoco>
