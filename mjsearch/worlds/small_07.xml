<mujoco model="small_07">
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
    <geom name="floor" class="floor" size="6.4 6.9 0.1" pos="5.4 5.9 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="5.45 0.05 0.6" pos="5.4 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="0.995 0.05 0.6" pos="0.945 5.4 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="2.365 0.05 0.6" pos="5.305 5.4 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="1.09 0.05 0.6" pos="9.76 5.4 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="0.955 0.05 0.6" pos="0.905 7.7 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="0.605 0.05 0.6" pos="3.465 7.7 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="1.46 0.05 0.6" pos="6.53 7.7 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="0.93 0.05 0.6" pos="9.92 7.7 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="5.45 0.05 0.6" pos="5.4 11.8 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="0.05 5.95 0.6" pos="0 5.9 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.05 2.1 0.6" pos="3.3 9.75 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 2.75 0.6" pos="5.1 2.7 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.05 2.075 0.6" pos="6.8 9.775 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="0.05 5.95 0.6" pos="10.8 5.9 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="1.77 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_01" class="furniture" size="0.25 0.45 0.55" pos="0.35 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="4.47 11.35 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="9.59 11.35 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_05" class="furniture" size="0.25 0.45 0.55" pos="7.15 11.25 0.55" type="box" material="cabinet"/>
    <site name="region/room_01" class="semantic" size="2.55 2.7 0.005" pos="2.55 2.7 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.85 2.7 0.005" pos="7.95 2.7 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="1.65 2.05 0.005" pos="1.65 9.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="1.75 2.05 0.005" pos="5.05 9.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="2 2.05 0.005" pos="8.8 9.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="3.4 1.15 0.005" pos="3.4 6.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="2 1.15 0.005" pos="8.8 6.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 6.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 6.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 6.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 6.55 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="5.4 5.9 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.482672"/>
    <numeric name="prior/room_02" size="1" data="0.175308"/>
    <numeric name="prior/room_03" size="1" data="0.087732"/>
    <numeric name="prior/room_04" size="1" data="0.083919"/>
    <numeric name="prior/room_05" size="1" data="0.143623"/>
    <numeric name="prior/corridor_01" size="1" data="0.01684"/>
    <numeric name="prior/corridor_02" size="1" data="0.009906"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "lab", "room_02": "meeting", "room_03": "office", "room_04": "office", "room_05": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 7, "seed": 7, "version": 1}]]></text>
  </custom>
</mujoco>
