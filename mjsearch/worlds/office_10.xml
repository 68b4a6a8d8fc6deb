<mujoco model="office_10">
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
    <geom name="floor" class="floor" size="9.05 6.65 0.1" pos="8.05 5.65 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="8.1 0.05 0.6" pos="8.05 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="0.7 0.05 0.6" pos="0.65 5.6 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.635 0.05 0.6" pos="3.985 5.6 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="3.805 0.05 0.6" pos="10.425 5.6 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="0.46 0.05 0.6" pos="15.69 5.6 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="0.29 0.05 0.6" pos="0.24 7.4 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="2.275 0.05 0.6" pos="3.805 7.4 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="1.495 0.05 0.6" pos="8.575 7.4 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="1.855 0.05 0.6" pos="12.925 7.4 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="0.185 0.05 0.6" pos="15.965 7.4 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="8.1 0.05 0.6" pos="8.05 11.3 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="0.05 5.7 0.6" pos="0 5.65 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.05 1.975 0.6" pos="3.3 9.375 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="0.05 2.85 0.6" pos="4.7 2.8 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="0.05 2 0.6" pos="8.1 9.35 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="0.05 2.85 0.6" pos="10.6 2.8 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="0.05 1.975 0.6" pos="12.6 9.375 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="0.05 5.7 0.6" pos="16.1 5.65 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="3.14 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_02" class="furniture" size="0.25 0.45 0.55" pos="10.25 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="15.18 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="1.45 10.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="4.58 10.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="10.74 10.85 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_06" class="furniture" size="0.25 0.45 0.55" pos="8.45 10.75 0.55" type="box" material="cabinet"/>
    <site name="region/room_01" class="semantic" size="2.35 2.8 0.005" pos="2.35 2.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.95 2.8 0.005" pos="7.65 2.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.75 2.8 0.005" pos="13.35 2.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="1.65 1.95 0.005" pos="1.65 9.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="2.4 1.95 0.005" pos="5.7 9.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="2.25 1.95 0.005" pos="10.35 9.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="1.75 1.95 0.005" pos="14.35 9.35 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="1.65 0.9 0.005" pos="1.65 6.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="4.65 0.9 0.005" pos="7.95 6.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="1.75 0.9 0.005" pos="14.35 6.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 6.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 6.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 6.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 6.5 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="8.05 5.65 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.093278"/>
    <numeric name="prior/room_02" size="1" data="0.150472"/>
    <numeric name="prior/room_03" size="1" data="0.30626"/>
    <numeric name="prior/room_04" size="1" data="0.081024"/>
    <numeric name="prior/room_05" size="1" data="0.087123"/>
    <numeric name="prior/room_06" size="1" data="0.133283"/>
    <numeric name="prior/room_07" size="1" data="0.123858"/>
    <numeric name="prior/corridor_01" size="1" data="0.005063"/>
    <numeric name="prior/corridor_02" size="1" data="0.014269"/>
    <numeric name="prior/corridor_03" size="1" data="0.00537"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "storage", "room_02": "kitchen", "room_03": "office", "room_04": "office", "room_05": "storage", "room_06": "office", "room_07": "lab"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 10, "seed": 10, "version": 1}]]></text>
  </custom>
</mujoco>
