<mujoco model="small_04">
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
    <geom name="floor" class="floor" size="6.3 6.8 0.1" pos="5.3 5.8 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="5.35 0.05 0.6" pos="5.3 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="0.99 0.05 0.6" pos="0.94 5.9 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="2.72 0.05 0.6" pos="5.65 5.9 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="0.64 0.05 0.6" pos="10.01 5.9 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="0.94 0.05 0.6" pos="0.89 7.9 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="2.465 0.05 0.6" pos="5.295 7.9 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="0.945 0.05 0.6" pos="9.705 7.9 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="5.35 0.05 0.6" pos="5.3 11.6 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="0.05 3 0.6" pos="0 2.95 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="0.05 1.9 0.6" pos="0 9.75 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.05 3 0.6" pos="4.6 2.95 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 1.9 0.6" pos="4.7 9.75 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.05 3 0.6" pos="10.6 2.95 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="0.05 1.9 0.6" pos="10.6 9.75 0.6" type="box"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="3.77 11.15 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_03" class="furniture" size="0.25 0.45 0.55" pos="0.35 11.05 0.55" type="box" material="cabinet"/>
    <site name="region/room_01" class="semantic" size="2.3 2.95 0.005" pos="2.3 2.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="3 2.95 0.005" pos="7.6 2.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.35 1.85 0.005" pos="2.35 9.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.95 1.85 0.005" pos="7.65 9.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 6.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 6.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 6.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 6.9 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="5.3 5.8 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.127446"/>
    <numeric name="prior/room_02" size="1" data="0.36878"/>
    <numeric name="prior/room_03" size="1" data="0.143398"/>
    <numeric name="prior/room_04" size="1" data="0.360376"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "storage", "room_02": "office", "room_03": "office", "room_04": "meeting"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 4, "seed": 4, "version": 1}]]></text>
  </custom>
</mujoco>
