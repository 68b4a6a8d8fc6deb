<mujoco model="small_08">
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
    <geom name="floor" class="floor" size="7.3 7.1 0.1" pos="6.3 6.1 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="6.35 0.05 0.6" pos="6.3 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="0.395 0.05 0.6" pos="0.345 4.3 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.225 0.05 0.6" pos="2.965 4.3 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="1.44 0.05 0.6" pos="6.63 4.3 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="1.79 0.05 0.6" pos="10.86 4.3 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="0.7 0.05 0.6" pos="0.65 6.7 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="2.24 0.05 0.6" pos="4.59 6.7 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="0.59 0.05 0.6" pos="8.42 6.7 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="1.32 0.05 0.6" pos="11.33 6.7 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="6.35 0.05 0.6" pos="6.3 12.2 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.05 6.15 0.6" pos="0 6.1 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 2.2 0.6" pos="3.3 2.15 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.05 2.8 0.6" pos="4.8 9.45 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="0.05 2.2 0.6" pos="7.2 2.15 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="0.05 2.775 0.6" pos="8.4 9.475 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="0.05 6.15 0.6" pos="12.6 6.1 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="1.13 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_02" class="furniture" size="0.7 0.35 0.375" pos="5.49 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="9.08 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_03" class="furniture" size="0.25 0.45 0.55" pos="7.55 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="1.97 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="7.51 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="10.51 11.75 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="1.65 2.15 0.005" pos="1.65 2.15 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="1.95 2.15 0.005" pos="5.25 2.15 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.7 2.15 0.005" pos="9.9 2.15 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.4 2.75 0.005" pos="2.4 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="1.8 2.75 0.005" pos="6.6 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="2.1 2.75 0.005" pos="10.5 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="4.2 1.2 0.005" pos="4.2 5.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="2.1 1.2 0.005" pos="10.5 5.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="6.3 6.1 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.086104"/>
    <numeric name="prior/room_02" size="1" data="0.102441"/>
    <numeric name="prior/room_03" size="1" data="0.217915"/>
    <numeric name="prior/room_04" size="1" data="0.201746"/>
    <numeric name="prior/room_05" size="1" data="0.287226"/>
    <numeric name="prior/room_06" size="1" data="0.072862"/>
    <numeric name="prior/corridor_01" size="1" data="0.021137"/>
    <numeric name="prior/corridor_02" size="1" data="0.010569"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "office", "room_02": "office", "room_03": "kitchen", "room_04": "office", "room_05": "lab", "room_06": "kitchen"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 8, "seed": 8, "version": 1}]]></text>
  </custom>
</mujoco>
