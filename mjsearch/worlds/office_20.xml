<mujoco model="office_20">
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
    <geom name="floor" class="floor" size="10.8 13 0.1" pos="9.8 12 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="8.9 0.05 0.6" pos="10.75 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="1.19 0.05 0.6" pos="1.14 4.8 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.865 0.05 0.6" pos="5.195 4.8 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="1.31 0.05 0.6" pos="9.37 4.8 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="2.29 0.05 0.6" pos="13.97 4.8 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.195 0.05 0.6" pos="18.455 4.8 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="0.9 0.05 0.6" pos="2.8 6.5 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="1.545 0.05 0.6" pos="6.245 6.5 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="0.645 0.05 0.6" pos="9.435 6.5 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="3.525 0.05 0.6" pos="14.605 6.5 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.26 0.05 0.6" pos="19.39 6.5 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="8.9 0.05 0.6" pos="10.75 11 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.905 0.05 0.6" pos="2.805 16.7 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="2.935 0.05 0.6" pos="7.645 16.7 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="1.795 0.05 0.6" pos="13.375 16.7 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="0.39 0.05 0.6" pos="16.56 16.7 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="1.2 0.05 0.6" pos="1.15 19 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="1.85 0.05 0.6" pos="5.2 19 0.6" type="box"/>
    <geom name="wall/018" class="wall" size="1.625 0.05 0.6" pos="9.675 19 0.6" type="box"/>
    <geom name="wall/019" class="wall" size="1.635 0.05 0.6" pos="13.935 19 0.6" type="box"/>
    <geom name="wall/020" class="wall" size="0.19 0.05 0.6" pos="16.76 19 0.6" type="box"/>
    <geom name="wall/021" class="wall" size="7.55 0.05 0.6" pos="9.4 24 0.6" type="box"/>
    <geom name="wall/022" class="wall" size="0.05 7.15 0.6" pos="0 11.9 0.6" type="box"/>
    <geom name="wall/023" class="wall" size="0.05 2.425 0.6" pos="1.9 2.375 0.6" type="box"/>
    <geom name="wall/024" class="wall" size="0.05 5.1 0.6" pos="1.9 11.6 0.6" type="box"/>
    <geom name="wall/025" class="wall" size="0.05 2.525 0.6" pos="1.9 21.525 0.6" type="box"/>
    <geom name="wall/026" class="wall" size="0.05 2.45 0.6" pos="6 2.4 0.6" type="box"/>
    <geom name="wall/027" class="wall" size="0.05 2.55 0.6" pos="6.2 21.5 0.6" type="box"/>
    <geom name="wall/028" class="wall" size="0.05 2.3 0.6" pos="6.3 8.75 0.6" type="box"/>
    <geom name="wall/029" class="wall" size="0.05 2.9 0.6" pos="7.5 13.85 0.6" type="box"/>
    <geom name="wall/030" class="wall" size="0.05 2.275 0.6" pos="9.6 8.775 0.6" type="box"/>
    <geom name="wall/031" class="wall" size="0.05 2.45 0.6" pos="9.9 2.4 0.6" type="box"/>
    <geom name="wall/032" class="wall" size="0.05 2.525 0.6" pos="10.1 21.525 0.6" type="box"/>
    <geom name="wall/033" class="wall" size="0.05 2.9 0.6" pos="13.2 13.85 0.6" type="box"/>
    <geom name="wall/034" class="wall" size="0.05 2.55 0.6" pos="13.3 21.5 0.6" type="box"/>
    <geom name="wall/035" class="wall" size="0.05 2.45 0.6" pos="15.1 2.4 0.6" type="box"/>
    <geom name="wall/036" class="wall" size="0.05 2.3 0.6" pos="15.6 8.75 0.6" type="box"/>
    <geom name="wall/037" class="wall" size="0.05 6.55 0.6" pos="16.9 17.5 0.6" type="box"/>
    <geom name="wall/038" class="wall" size="0.05 5.55 0.6" pos="19.6 5.5 0.6" type="box"/>
    <geom name="furniture/desk_02" class="furniture" size="0.7 0.35 0.375" pos="7.88 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_04" class="furniture" size="0.25 0.45 0.55" pos="15.45 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="4.97 10.55 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_05" class="furniture" size="0.25 0.45 0.55" pos="2.25 10.45 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="8.77 10.55 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_06" class="furniture" size="0.25 0.45 0.55" pos="6.65 10.45 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_07" class="furniture" size="0.7 0.35 0.375" pos="11.84 10.55 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_08" class="furniture" size="0.7 0.35 0.375" pos="17.67 10.55 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_09" class="furniture" size="0.7 0.35 0.375" pos="4.53 11.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_10" class="furniture" size="0.25 0.45 0.55" pos="7.85 11.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_11" class="furniture" size="0.7 0.35 0.375" pos="15.71 11.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_12" class="furniture" size="0.7 0.35 0.375" pos="4.11 23.55 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_12" class="furniture" size="0.25 0.45 0.55" pos="2.25 23.45 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_13" class="furniture" size="0.7 0.35 0.375" pos="7.67 23.55 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="2.05 2.4 0.005" pos="3.95 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="1.95 2.4 0.005" pos="7.95 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.6 2.4 0.005" pos="12.5 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.25 2.4 0.005" pos="17.35 2.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="2.2 2.25 0.005" pos="4.1 8.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="1.65 2.25 0.005" pos="7.95 8.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="3 2.25 0.005" pos="12.6 8.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_08" class="semantic" size="2 2.25 0.005" pos="17.6 8.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_09" class="semantic" size="2.8 2.85 0.005" pos="4.7 13.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_10" class="semantic" size="2.85 2.85 0.005" pos="10.35 13.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_11" class="semantic" size="1.85 2.85 0.005" pos="15.05 13.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_12" class="semantic" size="2.15 2.5 0.005" pos="4.05 21.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_13" class="semantic" size="1.95 2.5 0.005" pos="8.15 21.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_14" class="semantic" size="1.6 2.5 0.005" pos="11.7 21.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_15" class="semantic" size="1.8 2.5 0.005" pos="15.1 21.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="0.95 0.85 0.005" pos="0.95 5.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01/1" class="semantic" size="3.85 0.85 0.005" pos="5.75 5.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="5 0.85 0.005" pos="14.6 5.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="0.95 1.15 0.005" pos="0.95 17.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03/1" class="semantic" size="4.1 1.15 0.005" pos="6 17.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04" class="semantic" size="3.4 1.15 0.005" pos="13.5 17.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_05" class="semantic" size="0.95 5.1 0.005" pos="0.95 11.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.65 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.65 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.65 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.65 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="9.8 12 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.053308"/>
    <numeric name="prior/room_02" size="1" data="0.037097"/>
    <numeric name="prior/room_03" size="1" data="0.08084"/>
    <numeric name="prior/room_04" size="1" data="0.051699"/>
    <numeric name="prior/room_05" size="1" data="0.051957"/>
    <numeric name="prior/room_06" size="1" data="0.061343"/>
    <numeric name="prior/room_07" size="1" data="0.050743"/>
    <numeric name="prior/room_08" size="1" data="0.037565"/>
    <numeric name="prior/room_09" size="1" data="0.146833"/>
    <numeric name="prior/room_10" size="1" data="0.075677"/>
    <numeric name="prior/room_11" size="1" data="0.039494"/>
    <numeric name="prior/room_12" size="1" data="0.14376"/>
    <numeric name="prior/room_13" size="1" data="0.032716"/>
    <numeric name="prior/room_14" size="1" data="0.061486"/>
    <numeric name="prior/room_15" size="1" data="0.040862"/>
    <numeric name="prior/corridor_01" size="1" data="0.00617"/>
    <numeric name="prior/corridor_02" size="1" data="0.006427"/>
    <numeric name="prior/corridor_03" size="1" data="0.008783"/>
    <numeric name="prior/corridor_04" size="1" data="0.005913"/>
    <numeric name="prior/corridor_05" size="1" data="0.007327"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "office", "room_02": "office", "room_03": "meeting", "room_04": "office", "room_05": "office", "room_06": "meeting", "room_07": "office", "room_08": "office", "room_09": "lab", "room_10": "meeting", "room_11": "office", "room_12": "lab", "room_13": "office", "room_14": "office", "room_15": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 20, "seed": 20, "version": 1}]]></text>
  </custom>
</mujoco>
