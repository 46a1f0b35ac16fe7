<robot name="onshape">
  <link name="pelvis">
    <visual>
      <origin xyz="0.0052896480599793462354 -0.01000317482487120789 0.025308433594891162344" rpy="8.458656373145058322e-60 3.772686809988702287e-16 -1.570796326794896558" />
      <geometry>
        <mesh filename="package:///pelvis.stl" />
      </geometry>
      <material name="pelvis_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="0.0052896480599793462354 -0.01000317482487120789 0.025308433594891162344" rpy="8.458656373145058322e-60 3.772686809988702287e-16 -1.570796326794896558" />
      <geometry>
        <mesh filename="package:///pelvis.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.0042027897810865549877 -0.0092703853609574869005 0.072405661133973495125" rpy="0 0 0" />
      <mass value="8.7355442441545410048" />
      <inertia ixx="0.058771294218818298516" ixy="-5.2639610273089884021e-05" ixz="0.00055721012109634577344" iyy="0.031663896984782710642" iyz="-4.8961509769202504977e-05" izz="0.049867657752519951864" />
    </inertial>
  </link>
  <link name="hip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="hip_frame" type="fixed">
    <origin xyz="2.4027501270446963816e-19 -8.0668890063688602149e-19 -8.6736173798840393239e-19" rpy="-3.141592653589793116 1.7136028460806416378e-59 8.2107331894032250249e-48" />
    <parent link="pelvis" />
    <child link="hip" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="hip_pitch">
    <visual>
      <origin xyz="0.09058214646746355625 0 -0.062833767408327634296" rpy="1.570796326794896558 -0 -1.4231490279664176891e-32" />
      <geometry>
        <mesh filename="package:///hip_pitch.stl" />
      </geometry>
      <material name="hip_pitch_material">
        <color rgba="0.76862745098039220171 0.88627450980392152857 0.95294117647058818044 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="0.09058214646746355625 0 -0.062833767408327634296" rpy="1.570796326794896558 -0 -1.4231490279664176891e-32" />
      <geometry>
        <mesh filename="package:///hip_pitch.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.00083651382733319901153 -1.2618375278770860974e-08 -0.035798661871400030976" rpy="0 0 0" />
      <mass value="0.42769823216959057532" />
      <inertia ixx="0.00027652759259425284703" ixy="-7.2315305064593951922e-10" ixz="7.0109369908790630795e-07" iyy="0.00021039787154665759591" iyz="7.0417748847791129144e-11" izz="0.00018656027810815987641" />
    </inertial>
  </link>
  <link name="hip_roll">
    <visual>
      <origin xyz="-0.024999999999999994449 6.9388939039072283776e-18 -0.069698146467463528708" rpy="1.570796326794896558 1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///hip_roll.stl" />
      </geometry>
      <material name="hip_roll_material">
        <color rgba="0.64705882352941179736 0.64705882352941179736 0.64705882352941179736 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="-0.024999999999999994449 6.9388939039072283776e-18 -0.069698146467463528708" rpy="1.570796326794896558 1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///hip_roll.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="3.8220867443206074654e-11 3.3484809405395095818e-09 -0.057435343018964864215" rpy="0 0 0" />
      <mass value="1.2959080246959100435" />
      <inertia ixx="0.0020562842991710956857" ixy="-3.802138150545888636e-10" ixz="-1.000834049733747164e-11" iyy="0.0015559242981495089667" iyz="-1.3019495122341234576e-10" izz="0.0010482890104324224956" />
    </inertial>
  </link>
  <link name="tigh">
    <visual>
      <origin xyz="0 0 0" rpy="1.570796326794896558 -0 0" />
      <geometry>
        <mesh filename="package:///tigh.stl" />
      </geometry>
      <material name="tigh_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796326794896558 -0 0" />
      <geometry>
        <mesh filename="package:///tigh.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.059833900317918152501 -2.8122517795711364228e-23 -0.034807621004241583174" rpy="0 0 0" />
      <mass value="5.2649983018850576855" />
      <inertia ixx="0.0084382861715282982129" ixy="2.6957388601301870095e-52" ixz="6.0604266929418263929e-05" iyy="0.024336021993166756516" iyz="2.3428306070913834779e-49" izz="0.028334336246102848067" />
    </inertial>
  </link>
  <link name="shin">
    <visual>
      <origin xyz="-1.7208456881689926377e-15 1.415534356397074589e-15 -0.024999999999999994449" rpy="8.9813364405285695636e-33 6.2600457281673100175e-33 4.5147547999704484533e-17" />
      <geometry>
        <mesh filename="package:///shin.stl" />
      </geometry>
      <material name="shin_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="-1.7208456881689926377e-15 1.415534356397074589e-15 -0.024999999999999994449" rpy="8.9813364405285695636e-33 6.2600457281673100175e-33 4.5147547999704484533e-17" />
      <geometry>
        <mesh filename="package:///shin.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.17050720138957606298 0.035879975072809808245 -0.024999971042665759119" rpy="0 0 0" />
      <mass value="3.7252128758811817733" />
      <inertia ixx="0.0037320785107725594487" ixy="-0.0088054533115175890462" ixz="-2.1131707262425424471e-08" iyy="0.1010168057821218407" iyz="-8.2452677648014620995e-11" izz="0.10342087112755619926" />
    </inertial>
  </link>
  <link name="tarsus">
    <visual>
      <origin xyz="2.7755575615628913511e-17 0 -2.7755575615628913511e-17" rpy="1.570796326794896558 1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///tarsus.stl" />
      </geometry>
      <material name="tarsus_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="2.7755575615628913511e-17 0 -2.7755575615628913511e-17" rpy="1.570796326794896558 1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///tarsus.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.12570284556691851963 -0.028964427900372079899 1.1998011717215958856e-09" rpy="0 0 0" />
      <mass value="1.9514091738133039211" />
      <inertia ixx="0.00090747340791778418993" ixy="-0.0014058213619610668288" ixz="-4.831531026472870022e-09" iyy="0.039551615869776603207" iyz="7.6968675104605121137e-10" izz="0.039785175963499820606" />
    </inertial>
  </link>
  <link name="servo_gauche">
    <visual>
      <origin xyz="0.059638215608785460908 -0.032908000000000048324 0.025499999999999994893" rpy="-1.570796326794896558 -1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///servo_gauche.stl" />
      </geometry>
      <material name="servo_gauche_material">
        <color rgba="0.2313725490196078538 0.38039215686274507888 0.7058823529411765163 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="0.059638215608785460908 -0.032908000000000048324 0.025499999999999994893" rpy="-1.570796326794896558 -1.570796326794896558 0" />
      <geometry>
        <mesh filename="package:///servo_gauche.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-1.3830551525544552855e-16 0.010366533047759224351 -0.0037397150789756643426" rpy="0 0 0" />
      <mass value="0.036859930614085441303" />
      <inertia ixx="1.7006894639120661851e-05" ixy="4.6097868502253713061e-23" ixz="6.647877170026933496e-25" iyy="3.8889545571425613221e-06" iyz="6.0903137687314820055e-08" izz="2.0463427735235594537e-05" />
    </inertial>
  </link>
  <link name="half_planta_rode">
    <visual>
      <origin xyz="-0.033087769167332872766 0.053582605263606364332 1.1102230246251565404e-16" rpy="1.570796326794896558 3.8073761694202504383e-18 -4.2222586500803060631e-17" />
      <geometry>
        <mesh filename="package:///half_planta_rode.stl" />
      </geometry>
      <material name="half_planta_rode_material">
        <color rgba="0.64705882352941179736 0.64705882352941179736 0.64705882352941179736 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="-0.033087769167332872766 0.053582605263606364332 1.1102230246251565404e-16" rpy="1.570796326794896558 3.8073761694202504383e-18 -4.2222586500803060631e-17" />
      <geometry>
        <mesh filename="package:///half_planta_rode.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="1.3877787807814456755e-17 6.9388939039072283776e-17 -0.087499999999999869549" rpy="0 0 0" />
      <mass value="0.083497642246191217108" />
      <inertia ixx="0.00021426712674322092624" ixy="-8.3601278507015216381e-21" ixz="-8.0376741654292239883e-22" iyy="0.00021426712674322087203" iyz="2.837255708018325016e-22" izz="2.3483711881741274472e-06" />
    </inertial>
  </link>
  <link name="closedloop1_A">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="closedloop1_A_frame" type="fixed">
    <origin xyz="-1.2143064331837649661e-17 -5.5511151231257827021e-17 -0.17499999999999993339" rpy="-3.9998783488706165629e-16 -3.1371620499754781664e-16 -1.9299084021460934093e-16" />
    <parent link="half_planta_rode" />
    <child link="closedloop1_A" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="motor_ankle" type="revolute">
    <origin xyz="-0.059638215608785377642 -0.032907999999999826279 0.025499999999999869993" rpy="3.141592653589793116 -7.1015003008495024371e-17 0.7436019737804375751" />
    <parent link="tarsus" />
    <child link="servo_gauche" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="foot_2">
    <visual>
      <origin xyz="-2.2204460492503130808e-16 1.1102230246251565404e-16 0" rpy="1.570796326794896558 -6.2323199139758015566e-33 7.1805558142108769934e-18" />
      <geometry>
        <mesh filename="package:///foot_2.stl" />
      </geometry>
      <material name="foot_2_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="-2.2204460492503130808e-16 1.1102230246251565404e-16 0" rpy="1.570796326794896558 -6.2323199139758015566e-33 7.1805558142108769934e-18" />
      <geometry>
        <mesh filename="package:///foot_2.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.014287998685707195556 0.032253945350027235506 -0.0026660152704744283225" rpy="0 0 0" />
      <mass value="0.17448227435667082452" />
      <inertia ixx="5.2567157420267278433e-05" ixy="-1.6604838237818246886e-05" ixz="8.7365269244383003343e-07" iyy="0.00033057643362990456757" iyz="-3.827887181877307809e-07" izz="0.00037817051385646583425" />
    </inertial>
  </link>
  <link name="foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="foot_frame" type="fixed">
    <origin xyz="0.017437288551799601244 0.053494595659102195384 -5.5511151231257827021e-17" rpy="1.570796326794896558 -2.579690608625463243e-32 7.5189606883587088013e-17" />
    <parent link="foot_2" />
    <child link="foot" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="half_planta_rode_2">
    <visual>
      <origin xyz="-0.0330877691673329144 0.053582605263606308821 0" rpy="1.570796326794896558 5.0303772435417606988e-17 -1.9788317421788368492e-32" />
      <geometry>
        <mesh filename="package:///half_planta_rode.stl" />
      </geometry>
      <material name="half_planta_rode_material">
        <color rgba="0.64705882352941179736 0.64705882352941179736 0.64705882352941179736 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="-0.0330877691673329144 0.053582605263606308821 0" rpy="1.570796326794896558 5.0303772435417606988e-17 -1.9788317421788368492e-32" />
      <geometry>
        <mesh filename="package:///half_planta_rode.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-3.4694469519536141888e-17 6.9388939039072283776e-18 -0.087499999999999980571" rpy="0 0 0" />
      <mass value="0.083497642246191217108" />
      <inertia ixx="0.00021426712674322092624" ixy="-9.286551732173918451e-36" ixz="-1.0650013813605857068e-20" iyy="0.00021426712674322092624" iyz="7.7692562308048658726e-36" izz="2.3483711881741274472e-06" />
    </inertial>
  </link>
  <link name="closedloop1_B">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="closedloop1_B_frame" type="fixed">
    <origin xyz="-1.1102230246251565404e-16 0 -0.17499999999999993339" rpy="3.1415926535897926719 2.2472903567366436713e-16 1.9179309870310918033e-17" />
    <parent link="half_planta_rode_2" />
    <child link="closedloop1_B" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="free_ankle" type="revolute">
    <origin xyz="-0.40817321560878561115 -0.040051999999999754465 -8.3266726846886740532e-17" rpy="-4.8132115049734420068e-17 5.2714015325247162167e-17 3.0436779078917255426" />
    <parent link="tarsus" />
    <child link="foot_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="half_hachil_rode">
    <visual>
      <origin xyz="7.6327832942979512154e-17 0 0" rpy="1.570796326794896558 -3.2949489739710725635e-17 -3.39350543265871423e-31" />
      <geometry>
        <mesh filename="package:///half_hachil_rode.stl" />
      </geometry>
      <material name="half_hachil_rode_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="7.6327832942979512154e-17 0 0" rpy="1.570796326794896558 -3.2949489739710725635e-17 -3.39350543265871423e-31" />
      <geometry>
        <mesh filename="package:///half_hachil_rode.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="6.3459955094325992158e-17 -6.0542399339965078733e-19 -0.12549999999999997269" rpy="0 0 0" />
      <mass value="0.11975947545025139584" />
      <inertia ixx="0.00063043134369362649212" ixy="1.1195864174534476332e-33" ixz="2.1117745988827731524e-20" iyy="0.00063043134369362649212" iyz="-3.33784892917892421e-34" izz="3.3682352470383217367e-06" />
    </inertial>
  </link>
  <link name="closedloop2_A">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="closedloop2_A_frame" type="fixed">
    <origin xyz="7.6327832942979512154e-17 2.7755575615628913511e-17 -0.25100000000000000089" rpy="-3.141592653589793116 -6.2578735636897098849e-17 -5.5511151231110433291e-17" />
    <parent link="half_hachil_rode" />
    <child link="closedloop2_A" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="free_knee" type="revolute">
    <origin xyz="0.49538451785003045913 0.066440389713804448579 -0.025000000000000022204" rpy="3.141592653589793116 7.7855609943435923412e-32 -1.57079632679489678" />
    <parent link="shin" />
    <child link="tarsus" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_knee" type="revolute">
    <origin xyz="0.11999999999999999556 0 0" rpy="3.141592653589793116 -1.2509380223995319123e-32 0.89341897777118783885" />
    <parent link="tigh" />
    <child link="shin" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="half_hachil_rode_2">
    <visual>
      <origin xyz="0 0 0" rpy="1.570796326794896558 -0 -5.8367148812184334304e-33" />
      <geometry>
        <mesh filename="package:///half_hachil_rode.stl" />
      </geometry>
      <material name="half_hachil_rode_material">
        <color rgba="0.61568627450980395466 0.81176470588235294379 0.92941176470588238168 1.0" />
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796326794896558 -0 -5.8367148812184334304e-33" />
      <geometry>
        <mesh filename="package:///half_hachil_rode.stl" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="3.5336872317229180845e-51 -6.054239933997339875e-19 -0.12549999999999997269" rpy="0 0 0" />
      <mass value="0.11975947545025139584" />
      <inertia ixx="0.00063043134369362649212" ixy="-7.359296010646245349e-36" ixz="0" iyy="0.00063043134369362649212" iyz="0" izz="3.3682352470383217367e-06" />
    </inertial>
  </link>
  <link name="closedloop2_B">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="1e-9" />
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" />
    </inertial>
  </link>
  <joint name="closedloop2_B_frame" type="fixed">
    <origin xyz="0 0 -0.25100000000000000089" rpy="0 -0 -5.8367148812184334304e-33" />
    <parent link="half_hachil_rode_2" />
    <child link="closedloop2_B" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="motor_tigh" type="revolute">
    <origin xyz="-0.024999999999999994449 -6.9388939039072283776e-18 -0.069698146467463528708" rpy="1.9890235727123534246e-47 1.5707963267948961139 0" />
    <parent link="hip_roll" />
    <child link="tigh" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_hip2" type="revolute">
    <origin xyz="-0.019115999999999976761 4.5009618254709948815e-10 -0.037728323691212151125" rpy="-1.5707963267948961139 -8.3200173597528512219e-32 -1.570796326794896336" />
    <parent link="hip_pitch" />
    <child link="hip_roll" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_hip1" type="revolute">
    <origin xyz="-0.019710351940020659489 -0.13804195854893208661 0.025308433594891127649" rpy="-3.141592653589793116 -1.570796326794896558 0" />
    <parent link="pelvis" />
    <child link="hip_pitch" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="servo_gauche_int1_1">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <link name="servo_gauche_int2_1">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <joint name="servo_gauche_half_planta_rode_rev0" type="revolute">
    <origin xyz="-3.3306690738754696213e-16 0.061228364595627748912 0.0063374999999999820366" />
    <parent link="servo_gauche" />
    <child link="servo_gauche_int1_1" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="servo_gauche_half_planta_rode_rev1" type="revolute">
    <parent link="servo_gauche_int1_1" />
    <child link="servo_gauche_int2_1" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="servo_gauche_half_planta_rode_rev2" type="revolute">
    <parent link="servo_gauche_int2_1" />
    <child link="half_planta_rode" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="foot_2_int1_2">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <link name="foot_2_int2_2">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <joint name="foot_2_half_planta_rode_2_rev0" type="revolute">
    <origin xyz="-0.044721183654949425712 0.032465595659102119974 0.0047499999999999764633" />
    <parent link="foot_2" />
    <child link="foot_2_int1_2" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="foot_2_half_planta_rode_2_rev1" type="revolute">
    <parent link="foot_2_int1_2" />
    <child link="foot_2_int2_2" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="foot_2_half_planta_rode_2_rev2" type="revolute">
    <parent link="foot_2_int2_2" />
    <child link="half_planta_rode_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="tarsus_int1_3">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <link name="tarsus_int2_3">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <joint name="tarsus_half_hachil_rode_rev0" type="revolute">
    <origin xyz="0.12533558857838403289 0.020589067772979641191 0" />
    <parent link="tarsus" />
    <child link="tarsus_int1_3" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tarsus_half_hachil_rode_rev1" type="revolute">
    <parent link="tarsus_int1_3" />
    <child link="tarsus_int2_3" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tarsus_half_hachil_rode_rev2" type="revolute">
    <parent link="tarsus_int2_3" />
    <child link="half_hachil_rode" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="tigh_int1_4">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <link name="tigh_int2_4">
    <inertial>
      <mass value="0.0" />
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0" />
    </inertial>
  </link>
  <joint name="tigh_half_hachil_rode_2_rev0" type="revolute">
    <origin xyz="0 0 0.071140999999999968151" />
    <parent link="tigh" />
    <child link="tigh_int1_4" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tigh_half_hachil_rode_2_rev1" type="revolute">
    <parent link="tigh_int1_4" />
    <child link="tigh_int2_4" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tigh_half_hachil_rode_2_rev2" type="revolute">
    <parent link="tigh_int2_4" />
    <child link="half_hachil_rode_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
</robot>
