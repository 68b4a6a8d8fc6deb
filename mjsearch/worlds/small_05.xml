<mujoco model="small_05">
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
    <geom name="floor" class="floor" size="6.05 6.6 0.1" pos="5.05 5.6 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="5.1 0.05 0.6" pos="5.05 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="2.325 0.05 0.6" pos="2.275 4.8 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.465 0.05 0.6" pos="7.065 4.8 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="0.31 0.05 0.6" pos="9.84 4.8 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="1.495 0.05 0.6" pos="1.445 7 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="2.225 0.05 0.6" pos="6.165 7 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="0.38 0.05 0.6" pos="9.77 7 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="5.1 0.05 0.6" pos="5.05 11.2 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="0.05 5.65 0.6" pos="0 5.6 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="0.05 2.15 0.6" pos="4.6 9.1 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.05 2.45 0.6" pos="5.9 2.4 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 5.65 0.6" pos="10.1 5.6 0.6" type="box"/>
    <geom name="furniture/cabinet_01" class="furniture" size="0.25 0.45 0.55" pos="0.35 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="2.84 10.75 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_04" class="furniture" size="0.25 0.45 0.55" pos="9.75 10.65 0.55" type="box" material="cabinet"/>
    <site name="region/room_01" class="semantic" size="2.95 2.4 0.005" pos="2.95 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.1 2.4 0.005" pos="8 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.3 2.1 0.005" pos="2.3 9.1 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.75 2.1 0.005" pos="7.35 9.1 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="5.05 1.1 0.005" pos="5.05 5.9 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="5.05 5.6 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.358819"/>
    <numeric name="prior/room_02" size="1" data="0.125787"/>
    <numeric name="prior/room_03" size="1" data="0.152624"/>
    <numeric name="prior/room_04" size="1" data="0.325607"/>
    <numeric name="prior/corridor_01" size="1" data="0.037163"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "office", "room_02": "kitchen", "room_03": "office", "room_04": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 5, "seed": 5, "version": 1}]]></text>
  </custom>
</mujoco>
