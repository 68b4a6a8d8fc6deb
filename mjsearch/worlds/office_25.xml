<mujoco model="office_25">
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
    <geom name="floor" class="floor" size="12.6 11.9 0.1" pos="11.6 10.9 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="9.05 0.05 0.6" pos="10.9 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="1.75 0.05 0.6" pos="1.7 4.4 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="0.84 0.05 0.6" pos="5.29 4.4 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="1.82 0.05 0.6" pos="8.95 4.4 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="0.935 0.05 0.6" pos="12.705 4.4 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.045 0.05 0.6" pos="15.685 4.4 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="1.11 0.05 0.6" pos="18.84 4.4 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="0.3 0.05 0.6" pos="2.2 6.2 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="2.05 0.05 0.6" pos="5.55 6.2 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="1.41 0.05 0.6" pos="10.01 6.2 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="1.03 0.05 0.6" pos="13.45 6.2 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="1.015 0.05 0.6" pos="16.495 6.2 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="0.72 0.05 0.6" pos="19.23 6.2 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="10.7 0.05 0.6" pos="12.55 9.7 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="0.84 0.05 0.6" pos="2.74 15.1 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="2.7 0.05 0.6" pos="7.28 15.1 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="1.745 0.05 0.6" pos="12.725 15.1 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="3.055 0.05 0.6" pos="18.525 15.1 0.6" type="box"/>
    <geom name="wall/018" class="wall" size="0.335 0.05 0.6" pos="22.915 15.1 0.6" type="box"/>
    <geom name="wall/019" class="wall" size="1.535 0.05 0.6" pos="1.485 17.1 0.6" type="box"/>
    <geom name="wall/020" class="wall" size="1.875 0.05 0.6" pos="5.895 17.1 0.6" type="box"/>
    <geom name="wall/021" class="wall" size="1.43 0.05 0.6" pos="10.2 17.1 0.6" type="box"/>
    <geom name="wall/022" class="wall" size="1.48 0.05 0.6" pos="14.11 17.1 0.6" type="box"/>
    <geom name="wall/023" class="wall" size="2.32 0.05 0.6" pos="18.91 17.1 0.6" type="box"/>
    <geom name="wall/024" class="wall" size="0.51 0.05 0.6" pos="22.74 17.1 0.6" type="box"/>
    <geom name="wall/025" class="wall" size="10.7 0.05 0.6" pos="12.55 21.8 0.6" type="box"/>
    <geom name="wall/026" class="wall" size="0.05 6.4 0.6" pos="0 10.75 0.6" type="box"/>
    <geom name="wall/027" class="wall" size="0.05 2.225 0.6" pos="1.9 2.175 0.6" type="box"/>
    <geom name="wall/028" class="wall" size="0.05 4.45 0.6" pos="1.9 10.65 0.6" type="box"/>
    <geom name="wall/029" class="wall" size="0.05 2.375 0.6" pos="1.9 19.475 0.6" type="box"/>
    <geom name="wall/030" class="wall" size="0.05 2.25 0.6" pos="5.6 2.2 0.6" type="box"/>
    <geom name="wall/031" class="wall" size="0.05 1.8 0.6" pos="5.9 7.95 0.6" type="box"/>
    <geom name="wall/032" class="wall" size="0.05 2.75 0.6" pos="6.8 12.4 0.6" type="box"/>
    <geom name="wall/033" class="wall" size="0.05 2.4 0.6" pos="6.9 19.45 0.6" type="box"/>
    <geom name="wall/034" class="wall" size="0.05 2.25 0.6" pos="8.9 2.2 0.6" type="box"/>
    <geom name="wall/035" class="wall" size="0.05 1.775 0.6" pos="9.5 7.975 0.6" type="box"/>
    <geom name="wall/036" class="wall" size="0.05 2.375 0.6" pos="10.9 19.475 0.6" type="box"/>
    <geom name="wall/037" class="wall" size="0.05 2.75 0.6" pos="12.1 12.4 0.6" type="box"/>
    <geom name="wall/038" class="wall" size="0.05 1.775 0.6" pos="12.9 7.975 0.6" type="box"/>
    <geom name="wall/039" class="wall" size="0.05 2.25 0.6" pos="13 2.2 0.6" type="box"/>
    <geom name="wall/040" class="wall" size="0.05 2.4 0.6" pos="14.3 19.45 0.6" type="box"/>
    <geom name="wall/041" class="wall" size="0.05 2.25 0.6" pos="16.4 2.2 0.6" type="box"/>
    <geom name="wall/042" class="wall" size="0.05 1.8 0.6" pos="16.4 7.95 0.6" type="box"/>
    <geom name="wall/043" class="wall" size="0.05 2.75 0.6" pos="17.4 12.4 0.6" type="box"/>
    <geom name="wall/044" class="wall" size="0.05 2.4 0.6" pos="17.9 19.45 0.6" type="box"/>
    <geom name="wall/045" class="wall" size="0.05 4.9 0.6" pos="19.9 4.85 0.6" type="box"/>
    <geom name="wall/046" class="wall" size="0.05 6.1 0.6" pos="23.2 15.75 0.6" type="box"/>
    <geom name="furniture/cabinet_01" class="furniture" size="0.25 0.45 0.55" pos="2.25 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/cabinet_03" class="furniture" size="0.25 0.45 0.55" pos="9.25 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="17.66 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_06" class="furniture" size="0.7 0.35 0.375" pos="4.95 9.25 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_07" class="furniture" size="0.25 0.45 0.55" pos="6.25 9.15 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_08" class="furniture" size="0.7 0.35 0.375" pos="10.79 9.25 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_08" class="furniture" size="0.25 0.45 0.55" pos="12.55 9.15 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_09" class="furniture" size="0.7 0.35 0.375" pos="15.29 9.25 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_10" class="furniture" size="0.7 0.35 0.375" pos="18.99 9.25 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_11" class="furniture" size="0.7 0.35 0.375" pos="5.63 10.15 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_12" class="furniture" size="0.7 0.35 0.375" pos="9.33 10.15 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_16" class="furniture" size="0.7 0.35 0.375" pos="8.8 21.35 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_17" class="furniture" size="0.25 0.45 0.55" pos="13.95 21.25 0.55" type="box" material="cabinet"/>
    <geom name="furniture/cabinet_18" class="furniture" size="0.25 0.45 0.55" pos="14.65 21.25 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_19" class="furniture" size="0.7 0.35 0.375" pos="21.41 21.35 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="1.85 2.2 0.005" pos="3.75 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="1.65 2.2 0.005" pos="7.25 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.05 2.2 0.005" pos="10.95 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="1.7 2.2 0.005" pos="14.7 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="1.75 2.2 0.005" pos="18.15 2.2 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="2 1.75 0.005" pos="3.9 7.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="1.8 1.75 0.005" pos="7.7 7.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_08" class="semantic" size="1.7 1.75 0.005" pos="11.2 7.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_09" class="semantic" size="1.75 1.75 0.005" pos="14.65 7.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_10" class="semantic" size="1.75 1.75 0.005" pos="18.15 7.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_11" class="semantic" size="2.45 2.7 0.005" pos="4.35 12.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_12" class="semantic" size="2.65 2.7 0.005" pos="9.45 12.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_13" class="semantic" size="2.65 2.7 0.005" pos="14.75 12.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_14" class="semantic" size="2.9 2.7 0.005" pos="20.3 12.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_15" class="semantic" size="2.5 2.35 0.005" pos="4.4 19.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_16" class="semantic" size="2 2.35 0.005" pos="8.9 19.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_17" class="semantic" size="1.7 2.35 0.005" pos="12.6 19.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_18" class="semantic" size="1.8 2.35 0.005" pos="16.1 19.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_19" class="semantic" size="2.65 2.35 0.005" pos="20.55 19.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="0.95 0.9 0.005" pos="0.95 5.3 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01/1" class="semantic" size="3.8 0.9 0.005" pos="5.7 5.3 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="1.7 0.9 0.005" pos="11.2 5.3 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="3.5 0.9 0.005" pos="16.4 5.3 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04" class="semantic" size="0.95 1 0.005" pos="0.95 16.1 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04/1" class="semantic" size="4.5 1 0.005" pos="6.4 16.1 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_05" class="semantic" size="6.15 1 0.005" pos="17.05 16.1 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_06" class="semantic" size="0.95 4.45 0.005" pos="0.95 10.65 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 5.3 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 5.3 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 5.3 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 5.3 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="11.6 10.9 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.05896"/>
    <numeric name="prior/room_02" size="1" data="0.030378"/>
    <numeric name="prior/room_03" size="1" data="0.067411"/>
    <numeric name="prior/room_04" size="1" data="0.050773"/>
    <numeric name="prior/room_05" size="1" data="0.084517"/>
    <numeric name="prior/room_06" size="1" data="0.052883"/>
    <numeric name="prior/room_07" size="1" data="0.036977"/>
    <numeric name="prior/room_08" size="1" data="0.025011"/>
    <numeric name="prior/room_09" size="1" data="0.044742"/>
    <numeric name="prior/room_10" size="1" data="0.028968"/>
    <numeric name="prior/room_11" size="1" data="0.06253"/>
    <numeric name="prior/room_12" size="1" data="0.073141"/>
    <numeric name="prior/room_13" size="1" data="0.04795"/>
    <numeric name="prior/room_14" size="1" data="0.099299"/>
    <numeric name="prior/room_15" size="1" data="0.052455"/>
    <numeric name="prior/room_16" size="1" data="0.033983"/>
    <numeric name="prior/room_17" size="1" data="0.026324"/>
    <numeric name="prior/room_18" size="1" data="0.019653"/>
    <numeric name="prior/room_19" size="1" data="0.069168"/>
    <numeric name="prior/corridor_01" size="1" data="0.006016"/>
    <numeric name="prior/corridor_02" size="1" data="0.002153"/>
    <numeric name="prior/corridor_03" size="1" data="0.004433"/>
    <numeric name="prior/corridor_04" size="1" data="0.00767"/>
    <numeric name="prior/corridor_05" size="1" data="0.008655"/>
    <numeric name="prior/corridor_06" size="1" data="0.00595"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "meeting", "room_02": "office", "room_03": "meeting", "room_04": "office", "room_05": "lab", "room_06": "meeting", "room_07": "office", "room_08": "office", "room_09": "office", "room_10": "kitchen", "room_11": "meeting", "room_12": "office", "room_13": "office", "room_14": "meeting", "room_15": "kitchen", "room_16": "office", "room_17": "office", "room_18": "office", "room_19": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 25, "seed": 25, "version": 1}]]></text>
  </custom>
</mujoco>
