<mujoco model="office_30">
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
    <geom name="floor" class="floor" size="15.05 12.3 0.1" pos="14.05 11.3 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="13.15 0.05 0.6" pos="15 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="2.065 0.05 0.6" pos="2.015 5 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="2.66 0.05 0.6" pos="7.74 5 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="0.68 0.05 0.6" pos="12.08 5 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="1.725 0.05 0.6" pos="15.485 5 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.345 0.05 0.6" pos="19.555 5 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="2.06 0.05 0.6" pos="23.96 5 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="0.565 0.05 0.6" pos="27.585 5 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="0.875 0.05 0.6" pos="2.775 6.7 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="1.56 0.05 0.6" pos="6.21 6.7 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="2 0.05 0.6" pos="10.77 6.7 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="1.415 0.05 0.6" pos="15.185 6.7 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="2.025 0.05 0.6" pos="19.625 6.7 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="1.505 0.05 0.6" pos="24.155 6.7 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="0.745 0.05 0.6" pos="27.405 6.7 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="13.15 0.05 0.6" pos="15 12.2 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="1.135 0.05 0.6" pos="3.035 16.8 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="1.78 0.05 0.6" pos="6.95 16.8 0.6" type="box"/>
    <geom name="wall/018" class="wall" size="2.82 0.05 0.6" pos="12.55 16.8 0.6" type="box"/>
    <geom name="wall/019" class="wall" size="0.77 0.05 0.6" pos="17.14 16.8 0.6" type="box"/>
    <geom name="wall/020" class="wall" size="1.695 0.05 0.6" pos="20.605 16.8 0.6" type="box"/>
    <geom name="wall/021" class="wall" size="1.175 0.05 0.6" pos="24.475 16.8 0.6" type="box"/>
    <geom name="wall/022" class="wall" size="2.12 0.05 0.6" pos="2.07 18.5 0.6" type="box"/>
    <geom name="wall/023" class="wall" size="1.555 0.05 0.6" pos="6.745 18.5 0.6" type="box"/>
    <geom name="wall/024" class="wall" size="1.055 0.05 0.6" pos="10.355 18.5 0.6" type="box"/>
    <geom name="wall/025" class="wall" size="1.29 0.05 0.6" pos="13.7 18.5 0.6" type="box"/>
    <geom name="wall/026" class="wall" size="1.28 0.05 0.6" pos="17.27 18.5 0.6" type="box"/>
    <geom name="wall/027" class="wall" size="1.095 0.05 0.6" pos="20.645 18.5 0.6" type="box"/>
    <geom name="wall/028" class="wall" size="1.455 0.05 0.6" pos="24.195 18.5 0.6" type="box"/>
    <geom name="wall/029" class="wall" size="11.9 0.05 0.6" pos="13.75 22.6 0.6" type="box"/>
    <geom name="wall/030" class="wall" size="0.05 6.8 0.6" pos="0 11.75 0.6" type="box"/>
    <geom name="wall/031" class="wall" size="0.05 2.525 0.6" pos="1.9 2.475 0.6" type="box"/>
    <geom name="wall/032" class="wall" size="0.05 5.05 0.6" pos="1.9 11.75 0.6" type="box"/>
    <geom name="wall/033" class="wall" size="0.05 2.075 0.6" pos="1.9 20.575 0.6" type="box"/>
    <geom name="wall/034" class="wall" size="0.05 2.1 0.6" pos="5.7 20.55 0.6" type="box"/>
    <geom name="wall/035" class="wall" size="0.05 2.8 0.6" pos="6.1 9.45 0.6" type="box"/>
    <geom name="wall/036" class="wall" size="0.05 2.35 0.6" pos="6.8 14.5 0.6" type="box"/>
    <geom name="wall/037" class="wall" size="0.05 2.55 0.6" pos="7.2 2.5 0.6" type="box"/>
    <geom name="wall/038" class="wall" size="0.05 2.075 0.6" pos="9.7 20.575 0.6" type="box"/>
    <geom name="wall/039" class="wall" size="0.05 2.775 0.6" pos="10.7 9.475 0.6" type="box"/>
    <geom name="wall/040" class="wall" size="0.05 2.35 0.6" pos="11.1 14.5 0.6" type="box"/>
    <geom name="wall/041" class="wall" size="0.05 2.55 0.6" pos="11.8 2.5 0.6" type="box"/>
    <geom name="wall/042" class="wall" size="0.05 2.1 0.6" pos="13.6 20.55 0.6" type="box"/>
    <geom name="wall/043" class="wall" size="0.05 2.8 0.6" pos="15.1 9.45 0.6" type="box"/>
    <geom name="wall/044" class="wall" size="0.05 2.55 0.6" pos="16.2 2.5 0.6" type="box"/>
    <geom name="wall/045" class="wall" size="0.05 2.35 0.6" pos="17.1 14.5 0.6" type="box"/>
    <geom name="wall/046" class="wall" size="0.05 2.075 0.6" pos="17.7 20.575 0.6" type="box"/>
    <geom name="wall/047" class="wall" size="0.05 2.775 0.6" pos="19.8 9.475 0.6" type="box"/>
    <geom name="wall/048" class="wall" size="0.05 2.55 0.6" pos="20.2 2.5 0.6" type="box"/>
    <geom name="wall/049" class="wall" size="0.05 2.35 0.6" pos="20.9 14.5 0.6" type="box"/>
    <geom name="wall/050" class="wall" size="0.05 2.1 0.6" pos="21.3 20.55 0.6" type="box"/>
    <geom name="wall/051" class="wall" size="0.05 2.8 0.6" pos="23.8 9.45 0.6" type="box"/>
    <geom name="wall/052" class="wall" size="0.05 2.55 0.6" pos="24.1 2.5 0.6" type="box"/>
    <geom name="wall/053" class="wall" size="0.05 5.25 0.6" pos="25.6 17.4 0.6" type="box"/>
    <geom name="wall/054" class="wall" size="0.05 6.15 0.6" pos="28.1 6.1 0.6" type="box"/>
    <geom name="furniture/cabinet_01" class="furniture" size="0.25 0.45 0.55" pos="6.85 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_02" class="furniture" size="0.7 0.35 0.375" pos="8.36 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="13.11 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="17.63 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_04" class="furniture" size="0.25 0.45 0.55" pos="16.55 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="25.29 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_07" class="furniture" size="0.7 0.35 0.375" pos="4.76 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_08" class="furniture" size="0.7 0.35 0.375" pos="7.89 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_09" class="furniture" size="0.7 0.35 0.375" pos="14.14 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_10" class="furniture" size="0.7 0.35 0.375" pos="17.95 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_11" class="furniture" size="0.7 0.35 0.375" pos="21.12 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_12" class="furniture" size="0.7 0.35 0.375" pos="26.86 11.75 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_13" class="furniture" size="0.25 0.45 0.55" pos="6.45 12.75 0.55" type="box" material="cabinet"/>
    <geom name="furniture/cabinet_14" class="furniture" size="0.25 0.45 0.55" pos="7.15 12.75 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_15" class="furniture" size="0.7 0.35 0.375" pos="12.11 12.65 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_17" class="furniture" size="0.7 0.35 0.375" pos="22.37 12.65 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_20" class="furniture" size="0.7 0.35 0.375" pos="10.78 22.15 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_21" class="furniture" size="0.7 0.35 0.375" pos="16.37 22.15 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_22" class="furniture" size="0.7 0.35 0.375" pos="18.69 22.15 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_23" class="furniture" size="0.7 0.35 0.375" pos="22.5 22.15 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_23" class="furniture" size="0.25 0.45 0.55" pos="25.25 22.05 0.55" type="box" material="cabinet"/>
    <site name="region/room_01" class="semantic" size="2.65 2.5 0.005" pos="4.55 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.3 2.5 0.005" pos="9.5 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.2 2.5 0.005" pos="14 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2 2.5 0.005" pos="18.2 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="1.95 2.5 0.005" pos="22.15 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="2 2.5 0.005" pos="26.1 2.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="2.1 2.75 0.005" pos="4 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_08" class="semantic" size="2.3 2.75 0.005" pos="8.4 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_09" class="semantic" size="2.2 2.75 0.005" pos="12.9 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_10" class="semantic" size="2.35 2.75 0.005" pos="17.45 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_11" class="semantic" size="2 2.75 0.005" pos="21.8 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_12" class="semantic" size="2.15 2.75 0.005" pos="25.95 9.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_13" class="semantic" size="2.45 2.3 0.005" pos="4.35 14.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_14" class="semantic" size="2.15 2.3 0.005" pos="8.95 14.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_15" class="semantic" size="3 2.3 0.005" pos="14.1 14.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_16" class="semantic" size="1.9 2.3 0.005" pos="19 14.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_17" class="semantic" size="2.35 2.3 0.005" pos="23.25 14.5 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_18" class="semantic" size="1.9 2.05 0.005" pos="3.8 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_19" class="semantic" size="2 2.05 0.005" pos="7.7 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_20" class="semantic" size="1.95 2.05 0.005" pos="11.65 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_21" class="semantic" size="2.05 2.05 0.005" pos="15.65 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_22" class="semantic" size="1.8 2.05 0.005" pos="19.5 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_23" class="semantic" size="2.15 2.05 0.005" pos="23.45 20.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="0.95 0.85 0.005" pos="0.95 5.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01/1" class="semantic" size="4.4 0.85 0.005" pos="6.3 5.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="4.55 0.85 0.005" pos="15.25 5.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="4.15 0.85 0.005" pos="23.95 5.85 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04" class="semantic" size="0.95 0.85 0.005" pos="0.95 17.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04/1" class="semantic" size="3.9 0.85 0.005" pos="5.8 17.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_05" class="semantic" size="4 0.85 0.005" pos="13.7 17.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_06" class="semantic" size="3.95 0.85 0.005" pos="21.65 17.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_07" class="semantic" size="0.95 5.05 0.005" pos="0.95 11.75 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.85 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.85 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.85 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.85 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="14.05 11.3 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.111034"/>
    <numeric name="prior/room_02" size="1" data="0.055351"/>
    <numeric name="prior/room_03" size="1" data="0.03462"/>
    <numeric name="prior/room_04" size="1" data="0.034458"/>
    <numeric name="prior/room_05" size="1" data="0.0162"/>
    <numeric name="prior/room_06" size="1" data="0.087685"/>
    <numeric name="prior/room_07" size="1" data="0.041731"/>
    <numeric name="prior/room_08" size="1" data="0.03697"/>
    <numeric name="prior/room_09" size="1" data="0.073743"/>
    <numeric name="prior/room_10" size="1" data="0.053577"/>
    <numeric name="prior/room_11" size="1" data="0.040789"/>
    <numeric name="prior/room_12" size="1" data="0.031919"/>
    <numeric name="prior/room_13" size="1" data="0.023099"/>
    <numeric name="prior/room_14" size="1" data="0.058101"/>
    <numeric name="prior/room_15" size="1" data="0.05804"/>
    <numeric name="prior/room_16" size="1" data="0.015993"/>
    <numeric name="prior/room_17" size="1" data="0.03765"/>
    <numeric name="prior/room_18" size="1" data="0.015528"/>
    <numeric name="prior/room_19" size="1" data="0.021338"/>
    <numeric name="prior/room_20" size="1" data="0.031324"/>
    <numeric name="prior/room_21" size="1" data="0.02475"/>
    <numeric name="prior/room_22" size="1" data="0.025501"/>
    <numeric name="prior/room_23" size="1" data="0.037634"/>
    <numeric name="prior/corridor_01" size="1" data="0.005428"/>
    <numeric name="prior/corridor_02" size="1" data="0.004616"/>
    <numeric name="prior/corridor_03" size="1" data="0.00421"/>
    <numeric name="prior/corridor_04" size="1" data="0.00492"/>
    <numeric name="prior/corridor_05" size="1" data="0.004058"/>
    <numeric name="prior/corridor_06" size="1" data="0.004007"/>
    <numeric name="prior/corridor_07" size="1" data="0.005726"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "lab", "room_02": "office", "room_03": "kitchen", "room_04": "office", "room_05": "kitchen", "room_06": "meeting", "room_07": "office", "room_08": "kitchen", "room_09": "office", "room_10": "storage", "room_11": "office", "room_12": "office", "room_13": "storage", "room_14": "kitchen", "room_15": "office", "room_16": "storage", "room_17": "office", "room_18": "kitchen", "room_19": "kitchen", "room_20": "office", "room_21": "office", "room_22": "storage", "room_23": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 30, "seed": 30, "version": 1}]]></text>
  </custom>
</mujoco>
