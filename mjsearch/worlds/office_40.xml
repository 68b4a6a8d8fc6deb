<mujoco model="office_40">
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
    <geom name="floor" class="floor" size="14.15 19.7 0.1" pos="13.15 18.7 0" type="plane" material="floor"/>
    <geom name="wall/000" class="wall" size="12.15 0.05 0.6" pos="14.2 0 0.6" type="box"/>
    <geom name="wall/001" class="wall" size="1.64 0.05 0.6" pos="1.59 3.6 0.6" type="box"/>
    <geom name="wall/002" class="wall" size="1.52 0.05 0.6" pos="5.75 3.6 0.6" type="box"/>
    <geom name="wall/003" class="wall" size="2.58 0.05 0.6" pos="10.85 3.6 0.6" type="box"/>
    <geom name="wall/004" class="wall" size="1.49 0.05 0.6" pos="15.92 3.6 0.6" type="box"/>
    <geom name="wall/005" class="wall" size="1.995 0.05 0.6" pos="20.405 3.6 0.6" type="box"/>
    <geom name="wall/006" class="wall" size="1.475 0.05 0.6" pos="24.875 3.6 0.6" type="box"/>
    <geom name="wall/007" class="wall" size="0.31 0.05 0.6" pos="2.41 6 0.6" type="box"/>
    <geom name="wall/008" class="wall" size="1.79 0.05 0.6" pos="5.51 6 0.6" type="box"/>
    <geom name="wall/009" class="wall" size="3.265 0.05 0.6" pos="11.565 6 0.6" type="box"/>
    <geom name="wall/010" class="wall" size="0.9 0.05 0.6" pos="16.73 6 0.6" type="box"/>
    <geom name="wall/011" class="wall" size="2.105 0.05 0.6" pos="20.735 6 0.6" type="box"/>
    <geom name="wall/012" class="wall" size="1.255 0.05 0.6" pos="25.095 6 0.6" type="box"/>
    <geom name="wall/013" class="wall" size="12.15 0.05 0.6" pos="14.2 11.2 0.6" type="box"/>
    <geom name="wall/014" class="wall" size="1.62 0.05 0.6" pos="3.72 15.9 0.6" type="box"/>
    <geom name="wall/015" class="wall" size="0.755 0.05 0.6" pos="7.095 15.9 0.6" type="box"/>
    <geom name="wall/016" class="wall" size="2.885 0.05 0.6" pos="11.735 15.9 0.6" type="box"/>
    <geom name="wall/017" class="wall" size="1.77 0.05 0.6" pos="17.39 15.9 0.6" type="box"/>
    <geom name="wall/018" class="wall" size="1.965 0.05 0.6" pos="22.125 15.9 0.6" type="box"/>
    <geom name="wall/019" class="wall" size="0.28 0.05 0.6" pos="25.37 15.9 0.6" type="box"/>
    <geom name="wall/020" class="wall" size="0.58 0.05 0.6" pos="2.68 18.2 0.6" type="box"/>
    <geom name="wall/021" class="wall" size="2.585 0.05 0.6" pos="6.845 18.2 0.6" type="box"/>
    <geom name="wall/022" class="wall" size="1.88 0.05 0.6" pos="12.31 18.2 0.6" type="box"/>
    <geom name="wall/023" class="wall" size="1.58 0.05 0.6" pos="16.77 18.2 0.6" type="box"/>
    <geom name="wall/024" class="wall" size="1.21 0.05 0.6" pos="20.56 18.2 0.6" type="box"/>
    <geom name="wall/025" class="wall" size="1.44 0.05 0.6" pos="24.21 18.2 0.6" type="box"/>
    <geom name="wall/026" class="wall" size="11.8 0.05 0.6" pos="13.85 23.4 0.6" type="box"/>
    <geom name="wall/027" class="wall" size="0.97 0.05 0.6" pos="3.07 29.4 0.6" type="box"/>
    <geom name="wall/028" class="wall" size="1.15 0.05 0.6" pos="6.19 29.4 0.6" type="box"/>
    <geom name="wall/029" class="wall" size="2.965 0.05 0.6" pos="11.305 29.4 0.6" type="box"/>
    <geom name="wall/030" class="wall" size="2.44 0.05 0.6" pos="17.71 29.4 0.6" type="box"/>
    <geom name="wall/031" class="wall" size="0.85 0.05 0.6" pos="22 29.4 0.6" type="box"/>
    <geom name="wall/032" class="wall" size="2.37 0.05 0.6" pos="2.32 31.5 0.6" type="box"/>
    <geom name="wall/033" class="wall" size="0.36 0.05 0.6" pos="6.05 31.5 0.6" type="box"/>
    <geom name="wall/034" class="wall" size="3.015 0.05 0.6" pos="10.425 31.5 0.6" type="box"/>
    <geom name="wall/035" class="wall" size="0.8 0.05 0.6" pos="15.24 31.5 0.6" type="box"/>
    <geom name="wall/036" class="wall" size="1.735 0.05 0.6" pos="18.775 31.5 0.6" type="box"/>
    <geom name="wall/037" class="wall" size="0.67 0.05 0.6" pos="22.18 31.5 0.6" type="box"/>
    <geom name="wall/038" class="wall" size="10.4 0.05 0.6" pos="12.45 37.4 0.6" type="box"/>
    <geom name="wall/039" class="wall" size="0.05 14 0.6" pos="0 17.55 0.6" type="box"/>
    <geom name="wall/040" class="wall" size="0.05 1.825 0.6" pos="2.1 1.775 0.6" type="box"/>
    <geom name="wall/041" class="wall" size="0.05 4.95 0.6" pos="2.1 10.95 0.6" type="box"/>
    <geom name="wall/042" class="wall" size="0.05 5.6 0.6" pos="2.1 23.8 0.6" type="box"/>
    <geom name="wall/043" class="wall" size="0.05 2.975 0.6" pos="2.1 34.475 0.6" type="box"/>
    <geom name="wall/044" class="wall" size="0.05 1.85 0.6" pos="6 1.8 0.6" type="box"/>
    <geom name="wall/045" class="wall" size="0.05 2.65 0.6" pos="6 8.6 0.6" type="box"/>
    <geom name="wall/046" class="wall" size="0.05 3 0.6" pos="6.1 34.45 0.6" type="box"/>
    <geom name="wall/047" class="wall" size="0.05 2.65 0.6" pos="6.5 20.8 0.6" type="box"/>
    <geom name="wall/048" class="wall" size="0.05 3.05 0.6" pos="6.9 26.4 0.6" type="box"/>
    <geom name="wall/049" class="wall" size="0.05 2.4 0.6" pos="7.4 13.55 0.6" type="box"/>
    <geom name="wall/050" class="wall" size="0.05 2.975 0.6" pos="9.8 34.475 0.6" type="box"/>
    <geom name="wall/051" class="wall" size="0.05 1.85 0.6" pos="10.8 1.8 0.6" type="box"/>
    <geom name="wall/052" class="wall" size="0.05 2.625 0.6" pos="10.9 20.825 0.6" type="box"/>
    <geom name="wall/053" class="wall" size="0.05 2.625 0.6" pos="11.4 8.625 0.6" type="box"/>
    <geom name="wall/054" class="wall" size="0.05 3.05 0.6" pos="12.5 26.4 0.6" type="box"/>
    <geom name="wall/055" class="wall" size="0.05 2.4 0.6" pos="12.7 13.55 0.6" type="box"/>
    <geom name="wall/056" class="wall" size="0.05 2.975 0.6" pos="14.9 34.475 0.6" type="box"/>
    <geom name="wall/057" class="wall" size="0.05 2.625 0.6" pos="15.6 20.825 0.6" type="box"/>
    <geom name="wall/058" class="wall" size="0.05 1.85 0.6" pos="15.7 1.8 0.6" type="box"/>
    <geom name="wall/059" class="wall" size="0.05 2.4 0.6" pos="16.6 13.55 0.6" type="box"/>
    <geom name="wall/060" class="wall" size="0.05 2.625 0.6" pos="17 8.625 0.6" type="box"/>
    <geom name="wall/061" class="wall" size="0.05 3.05 0.6" pos="17 26.4 0.6" type="box"/>
    <geom name="wall/062" class="wall" size="0.05 3 0.6" pos="19.2 34.45 0.6" type="box"/>
    <geom name="wall/063" class="wall" size="0.05 2.65 0.6" pos="20.8 20.8 0.6" type="box"/>
    <geom name="wall/064" class="wall" size="0.05 1.85 0.6" pos="21.6 1.8 0.6" type="box"/>
    <geom name="wall/065" class="wall" size="0.05 2.4 0.6" pos="21.7 13.55 0.6" type="box"/>
    <geom name="wall/066" class="wall" size="0.05 2.65 0.6" pos="21.9 8.6 0.6" type="box"/>
    <geom name="wall/067" class="wall" size="0.05 7.05 0.6" pos="22.8 30.4 0.6" type="box"/>
    <geom name="wall/068" class="wall" size="0.05 6.15 0.6" pos="25.6 17.3 0.6" type="box"/>
    <geom name="wall/069" class="wall" size="0.05 5.65 0.6" pos="26.3 5.6 0.6" type="box"/>
    <geom name="furniture/desk_01" class="furniture" size="0.7 0.35 0.375" pos="4.33 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_01" class="furniture" size="0.25 0.45 0.55" pos="2.45 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_02" class="furniture" size="0.7 0.35 0.375" pos="7.58 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_02" class="furniture" size="0.25 0.45 0.55" pos="6.35 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_03" class="furniture" size="0.7 0.35 0.375" pos="13.64 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_04" class="furniture" size="0.7 0.35 0.375" pos="17.82 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_04" class="furniture" size="0.25 0.45 0.55" pos="21.25 0.55 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_05" class="furniture" size="0.7 0.35 0.375" pos="23.89 0.45 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_07" class="furniture" size="0.7 0.35 0.375" pos="8 10.75 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_08" class="furniture" size="0.7 0.35 0.375" pos="13.13 10.75 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_09" class="furniture" size="0.25 0.45 0.55" pos="17.35 10.65 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_10" class="furniture" size="0.7 0.35 0.375" pos="23.62 10.75 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_11" class="furniture" size="0.25 0.45 0.55" pos="2.45 11.75 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_12" class="furniture" size="0.7 0.35 0.375" pos="9.59 11.65 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_13" class="furniture" size="0.7 0.35 0.375" pos="15.25 11.65 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_13" class="furniture" size="0.25 0.45 0.55" pos="13.05 11.75 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_14" class="furniture" size="0.7 0.35 0.375" pos="20.27 11.65 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_14" class="furniture" size="0.25 0.45 0.55" pos="21.35 11.75 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_15" class="furniture" size="0.7 0.35 0.375" pos="22.73 11.65 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_17" class="furniture" size="0.7 0.35 0.375" pos="8.62 22.95 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_17" class="furniture" size="0.25 0.45 0.55" pos="6.85 22.85 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_19" class="furniture" size="0.7 0.35 0.375" pos="16.66 22.95 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_20" class="furniture" size="0.7 0.35 0.375" pos="24 22.95 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_21" class="furniture" size="0.7 0.35 0.375" pos="5.7 23.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_22" class="furniture" size="0.7 0.35 0.375" pos="8.32 23.85 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_23" class="furniture" size="0.7 0.35 0.375" pos="14.47 23.85 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_25" class="furniture" size="0.25 0.45 0.55" pos="2.45 36.85 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_26" class="furniture" size="0.7 0.35 0.375" pos="7.12 36.95 0.375" type="box" material="desk"/>
    <geom name="furniture/cabinet_27" class="furniture" size="0.25 0.45 0.55" pos="14.55 36.85 0.55" type="box" material="cabinet"/>
    <geom name="furniture/desk_28" class="furniture" size="0.7 0.35 0.375" pos="18 36.95 0.375" type="box" material="desk"/>
    <geom name="furniture/desk_29" class="furniture" size="0.7 0.35 0.375" pos="21.74 36.95 0.375" type="box" material="desk"/>
    <site name="region/room_01" class="semantic" size="1.95 1.8 0.005" pos="4.05 1.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_02" class="semantic" size="2.4 1.8 0.005" pos="8.4 1.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_03" class="semantic" size="2.45 1.8 0.005" pos="13.25 1.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_04" class="semantic" size="2.95 1.8 0.005" pos="18.65 1.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_05" class="semantic" size="2.35 1.8 0.005" pos="23.95 1.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_06" class="semantic" size="1.95 2.6 0.005" pos="4.05 8.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_07" class="semantic" size="2.7 2.6 0.005" pos="8.7 8.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_08" class="semantic" size="2.8 2.6 0.005" pos="14.2 8.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_09" class="semantic" size="2.45 2.6 0.005" pos="19.45 8.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_10" class="semantic" size="2.2 2.6 0.005" pos="24.1 8.6 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_11" class="semantic" size="2.65 2.35 0.005" pos="4.75 13.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_12" class="semantic" size="2.65 2.35 0.005" pos="10.05 13.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_13" class="semantic" size="1.95 2.35 0.005" pos="14.65 13.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_14" class="semantic" size="2.55 2.35 0.005" pos="19.15 13.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_15" class="semantic" size="1.95 2.35 0.005" pos="23.65 13.55 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_16" class="semantic" size="2.2 2.6 0.005" pos="4.3 20.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_17" class="semantic" size="2.2 2.6 0.005" pos="8.7 20.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_18" class="semantic" size="2.35 2.6 0.005" pos="13.25 20.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_19" class="semantic" size="2.6 2.6 0.005" pos="18.2 20.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_20" class="semantic" size="2.4 2.6 0.005" pos="23.2 20.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_21" class="semantic" size="2.4 3 0.005" pos="4.5 26.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_22" class="semantic" size="2.8 3 0.005" pos="9.7 26.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_23" class="semantic" size="2.25 3 0.005" pos="14.75 26.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_24" class="semantic" size="2.9 3 0.005" pos="19.9 26.4 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_25" class="semantic" size="2 2.95 0.005" pos="4.1 34.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_26" class="semantic" size="1.85 2.95 0.005" pos="7.95 34.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_27" class="semantic" size="2.55 2.95 0.005" pos="12.35 34.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_28" class="semantic" size="2.15 2.95 0.005" pos="17.05 34.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/room_29" class="semantic" size="1.8 2.95 0.005" pos="21 34.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01" class="semantic" size="1.05 1.2 0.005" pos="1.05 4.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_01/1" class="semantic" size="4.65 1.2 0.005" pos="6.75 4.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_02" class="semantic" size="2.8 1.2 0.005" pos="14.2 4.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_03" class="semantic" size="4.65 1.2 0.005" pos="21.65 4.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04" class="semantic" size="1.05 1.15 0.005" pos="1.05 17.05 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_04/1" class="semantic" size="4.4 1.15 0.005" pos="6.5 17.05 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_05" class="semantic" size="2.35 1.15 0.005" pos="13.25 17.05 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_06" class="semantic" size="5 1.15 0.005" pos="20.6 17.05 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_07" class="semantic" size="1.05 1.05 0.005" pos="1.05 30.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_07/1" class="semantic" size="3.85 1.05 0.005" pos="5.95 30.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_08" class="semantic" size="2.55 1.05 0.005" pos="12.35 30.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_09" class="semantic" size="3.95 1.05 0.005" pos="18.85 30.45 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_10" class="semantic" size="1.05 4.95 0.005" pos="1.05 10.95 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="region/corridor_11" class="semantic" size="1.05 5.6 0.005" pos="1.05 23.8 0.005" type="box" rgba="0.3 0.6 0.9 0.25"/>
    <site name="spawn/0" class="semantic" size="0.15" pos="0.6 4.8 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/1" class="semantic" size="0.15" pos="1.35 4.8 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/2" class="semantic" size="0.15" pos="2.1 4.8 0" rgba="0.2 0.2 0.9 0.5"/>
    <site name="spawn/3" class="semantic" size="0.15" pos="2.85 4.8 0" rgba="0.2 0.2 0.9 0.5"/>
    <light name="ceiling" castshadow="false" pos="13.15 18.7 6" dir="0.282216 0.188144 -0.940721" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" type="directional"/>
  </worldbody>

  <custom>
    <numeric name="prior/room_01" size="1" data="0.013229"/>
    <numeric name="prior/room_02" size="1" data="0.021257"/>
    <numeric name="prior/room_03" size="1" data="0.012528"/>
    <numeric name="prior/room_04" size="1" data="0.021364"/>
    <numeric name="prior/room_05" size="1" data="0.036328"/>
    <numeric name="prior/room_06" size="1" data="0.021363"/>
    <numeric name="prior/room_07" size="1" data="0.015171"/>
    <numeric name="prior/room_08" size="1" data="0.017739"/>
    <numeric name="prior/room_09" size="1" data="0.033575"/>
    <numeric name="prior/room_10" size="1" data="0.04142"/>
    <numeric name="prior/room_11" size="1" data="0.038888"/>
    <numeric name="prior/room_12" size="1" data="0.026173"/>
    <numeric name="prior/room_13" size="1" data="0.021999"/>
    <numeric name="prior/room_14" size="1" data="0.019397"/>
    <numeric name="prior/room_15" size="1" data="0.010638"/>
    <numeric name="prior/room_16" size="1" data="0.02123"/>
    <numeric name="prior/room_17" size="1" data="0.065233"/>
    <numeric name="prior/room_18" size="1" data="0.047577"/>
    <numeric name="prior/room_19" size="1" data="0.052352"/>
    <numeric name="prior/room_20" size="1" data="0.027997"/>
    <numeric name="prior/room_21" size="1" data="0.033047"/>
    <numeric name="prior/room_22" size="1" data="0.031029"/>
    <numeric name="prior/room_23" size="1" data="0.068742"/>
    <numeric name="prior/room_24" size="1" data="0.0391"/>
    <numeric name="prior/room_25" size="1" data="0.06911"/>
    <numeric name="prior/room_26" size="1" data="0.023546"/>
    <numeric name="prior/room_27" size="1" data="0.074029"/>
    <numeric name="prior/room_28" size="1" data="0.040649"/>
    <numeric name="prior/room_29" size="1" data="0.020674"/>
    <numeric name="prior/corridor_01" size="1" data="0.004422"/>
    <numeric name="prior/corridor_02" size="1" data="0.002172"/>
    <numeric name="prior/corridor_03" size="1" data="0.003607"/>
    <numeric name="prior/corridor_04" size="1" data="0.004052"/>
    <numeric name="prior/corridor_05" size="1" data="0.001747"/>
    <numeric name="prior/corridor_06" size="1" data="0.003717"/>
    <numeric name="prior/corridor_07" size="1" data="0.003326"/>
    <numeric name="prior/corridor_08" size="1" data="0.001731"/>
    <numeric name="prior/corridor_09" size="1" data="0.002681"/>
    <numeric name="prior/corridor_10" size="1" data="0.00336"/>
    <numeric name="prior/corridor_11" size="1" data="0.003801"/>
    <text name="mjsearch/info"><![CDATA[{"generator": "mjsearch.world.office", "kinds": {"room_01": "office", "room_02": "meeting", "room_03": "office", "room_04": "office", "room_05": "meeting", "room_06": "office", "room_07": "kitchen", "room_08": "kitchen", "room_09": "office", "room_10": "meeting", "room_11": "office", "room_12": "office", "room_13": "office", "room_14": "office", "room_15": "office", "room_16": "office", "room_17": "meeting", "room_18": "meeting", "room_19": "meeting", "room_20": "office", "room_21": "office", "room_22": "office", "room_23": "lab", "room_24": "office", "room_25": "lab", "room_26": "office", "room_27": "meeting", "room_28": "office", "room_29": "office"}, "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised", "regions": 40, "seed": 40, "version": 1}]]></text>
  </custom>
</mujoco>
