<mujoco model="office_06">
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
    <geom name="floor" class="floor" size="5.55 6.35 0.1" pos="4.55 5.35 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="4.6 0.05 0.6" pos="4.55 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="0.305 0.05 0.6" pos="0.255 4.4 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="2.71 0.05 0.6" pos="4.27 4.4 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="0.585 0.05 0.6" pos="8.565 4.4 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="1.35 0.05 0.6" pos="1.3 6.3 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.29 0.05 0.6" pos="4.94 6.3 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="0.96 0.05 0.6" pos="8.19 6.3 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="4.6 0.05 0.6" pos="4.55 10.7 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="0.05 5.4 0.6" pos="0 5.35 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="0.05 2.25 0.6" pos="3.7 2.2 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.05 2.225 0.6" pos="4.7 8.525 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 5.4 0.6" pos="9.1 5.35 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="2.59 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_02" class="furniture" size="0.7 0.35 0.375" pos="5.29 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="1.13 10.25 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="6.39 10.25 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="1.85 2.2 0.005" pos="1.85 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.7 2.2 0.005" pos="6.4 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.35 2.2 0.005" pos="2.35 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.2 2.2 0.005" pos="6.9 8.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="2.35 0.95 0.005" pos="2.35 5.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="2.2 0.95 0.005" pos="6.9 5.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.35 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.35 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.35 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.35 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="4.55 5.35 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.286819"/>
    <numeric name="prior/room_02" size="1" data="0.172531"/>
    <numeric name="prior/room_03" size="1" data="0.337712"/>
    <numeric name="prior/room_04" size="1" data="0.17074"/>
    <numeric name="prior/corridor_01" size="1" data="0.01663"/>
    <numeric name="prior/corridor_02" size="1" data="0.015568"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "lab", "room_02": "storage", "room_03": "office", "room_04": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 6, "seed": 6, "version": 1}]]></text>
  </custom>
</mujoco>
