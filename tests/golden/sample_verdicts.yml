exit_code: 1
inputs:
  abdomen_02000rpm_r1.csv: 958e2f66ce3d35c02013ce3319770100029ac584ca28a42d6aaa601db5bd8db3
  abdomen_02000rpm_r1.force.csv: fce0beba11d74f2c02a4b86685158ebddd1f42607c9b278c4301d60b2f83ce60
  abdomen_02000rpm_r2.csv: af7dffbe27e98c887ffa6517082985845e64ca4f8a2e807fae6e62713e497fb5
  abdomen_02000rpm_r2.force.csv: 31ee3f636584036b3d5120d0609ded643789c142b539f5470f8917278b3f5a56
  abdomen_03000rpm_r1.csv: f0a5c8b4539964eeab995ab31b79dc8b70624267a58cacc328ce3398b3c8c7f3
  abdomen_03000rpm_r1.force.csv: 406993fa72cbf311b0f8e0dfaafeecdae64947f68a4fcc0e7ac8ff3cb5d3a48a
  abdomen_03000rpm_r2.csv: db9d74e981e09debb2d719d7d15569e7501e3eb6917c8f8416f2539c8df8aebd
  abdomen_03000rpm_r2.force.csv: 4b77590d73e6c0009a43cc7ffde05fdf618f4d5e7c3c72de1f3d29069993f511
  abdomen_04000rpm_r1.csv: c445338efd1bce6e0e26756213c1fc2518a84501637b3c0ef4771a9da765734e
  abdomen_04000rpm_r1.force.csv: 226144e2549d4de939d3c521b542569dc482bb8cea15e7b4fb6cbccc69c36c7f
  abdomen_04000rpm_r2.csv: b6167d14230f4e3513b401030ae692d055e46ca77e06e9f83b1eab3740eb52b9
  abdomen_04000rpm_r2.force.csv: cd103f0aa9240b14b726a9f121bcb780d7e71cc18fdf8e12ceb415cb32168eba
  abdomen_05000rpm_r1.csv: 112f0ff5765e911ee2454d575892703ce155709d34737913bc2922fb8350b73d
  abdomen_05000rpm_r1.force.csv: 850530f56619c48b405ddaa9d29f91f31fa8a31c7594025a81fb2f60a29659a4
  abdomen_05000rpm_r2.csv: ffb595a80ed71fe6b503a1d0c0dd0edf34888be591dcae769ab43220c9be8829
  abdomen_05000rpm_r2.force.csv: 03b51dfff84290e648e68359fe4400798d1935f9d14d0a21508c44a01522daa2
  abdomen_06000rpm_r1.csv: 9307dc5ab95168df434bf84f35ac8366b5f5a6a98085a8a577dd5c970885b4a3
  abdomen_06000rpm_r1.force.csv: 6f5f3a30bbdd2f28e395a659134a59c18ac87cedbe5147e782e0d926ca1905fc
  abdomen_06000rpm_r2.csv: 505b18ec8d9c7dbd321b9f2c9b9e7847da87a3e2a8eae2e79eafbee26e812b67
  abdomen_06000rpm_r2.force.csv: 03c9e35ad35adfd7e6b8886e83cb028db96436e686116ad23d8b41981fa90b9f
  campaign.toml: 806bbe129e0f43ef9ea868ee4637f6cb9c32570c501afe733c1b655590f7bd64
  chest_02000rpm_r1.csv: 8992f6986f166814cb6bc838a5be02966fd9613c919215d8bd9cab2535e88604
  chest_02000rpm_r1.force.csv: c5a03c220bc14d57458ce63d67fd7a6d9401c5fdef0a3e79be27ba62a69073d7
  chest_02000rpm_r2.csv: 764750ee54133644e2c8b07e4694ed6b5513c4b2764e311b758484ea6ba94d0a
  chest_02000rpm_r2.force.csv: f5b06bc9e6ac453287eb678f83af5d4464ef90eaba6f914f36e09c7b02bc777e
  chest_03000rpm_r1.csv: 78bd38b01202c817f34c27334c7ce55ffb36554750480f78be5e4ed1b38965ce
  chest_03000rpm_r1.force.csv: 41b07ad8d790d47df2cd0c2515b20eb4c8dc55c3613799b3e62855aaa4160d75
  chest_03000rpm_r2.csv: 5246f010855dcae8c762d51012114933fc733cd5f5d981fee132313ae7cc216a
  chest_03000rpm_r2.force.csv: 524b4384658e544b51d69daecb5e791eb087f646cd14b09a131e12a6463e40dc
  chest_04000rpm_r1.csv: eabecd1a64241f4a5d401b34b491d8cb3c008198bf0d8b77e4102aa3cca254bc
  chest_04000rpm_r1.force.csv: 15293615195a1c968a753f9b731ace3ce36e170ee6529d28f539bc2b64229537
  chest_04000rpm_r2.csv: 44af4e19061ff86a1b77a08fc14c19567c9fc71b5ccd79cfe0239bfd40e7e3fb
  chest_04000rpm_r2.force.csv: 6fca5ebe1f2c9111ba864bc882a47966b4fd0fbf0078dee7de4c23417924cb72
  chest_05000rpm_r1.csv: de8bbe6ffc9d08cdee05f80b546f68b2e6c3f18ec970a7e6f7417c510673160f
  chest_05000rpm_r1.force.csv: bb53c55c5d94148c24da8dd845526a7994c215e6b124db2e6d584a69c2eb3f04
  chest_05000rpm_r2.csv: c2b2f8d3b2675a9217bc1f31a236620a6e8172e56f493de1dc8e4655b4fbd833
  chest_05000rpm_r2.force.csv: f8c7f3813763b79e6aecc63190e6149fd22dc15090f759f8804a305f98dbc392
  chest_06000rpm_r1.csv: f0bbd726d69a318d171878ecff43fbf0d5f1935414a1dfb056c2c9efbb97318b
  chest_06000rpm_r1.force.csv: 3c908e6dfab8ce3232ecc015a2720685512a7745a685a0bf8a1735af9774cb63
  chest_06000rpm_r2.csv: a57e850a64b2c125d86fc724ae05e5bdc2ffc4a12b0a3416c6b6638564380a78
  chest_06000rpm_r2.force.csv: a0d60418e6956ce12edb023c45d33655c19ba3301bec06b5e3415d7e9f1b7fb9
  skull_and_forehead_02000rpm_r1.csv: 791ffdd3c8386d6e454f60f459f07794830fcc247d805a98f7ad9337d4e99b95
  skull_and_forehead_02000rpm_r1.force.csv: afc5b48c1ddcc6f9aa2d47f6f9193784d91a0528f739a129b0a1178ccdd497e2
  skull_and_forehead_02000rpm_r2.csv: a2cf4f3f8c33c92968e9e35d7ef8d5d5e1a7b86a15547ce4cceae8779f64d608
  skull_and_forehead_02000rpm_r2.force.csv: 8ac4002457a5b5c081b92cf43fe9889febcf5ba35929a91f2fe5467efb7d4100
  skull_and_forehead_03000rpm_r1.csv: 7a3838f20db0091a0b130fa76230d84455ebe6f301b5c00f4ddb2a954e7912f3
  skull_and_forehead_03000rpm_r1.force.csv: 99d5ded95c6ae08bd3b12c5ffa8f836679ded2ee0e50d69196eb1c3c8395a35c
  skull_and_forehead_03000rpm_r2.csv: 33179f4aac87b737a6bbc16c5c716c5eba023dac5926e455220551fcd68934d9
  skull_and_forehead_03000rpm_r2.force.csv: fd5bac63ac1f585b283e202baec183c75c5497c0d3fb1ac9a776642325832ddb
  skull_and_forehead_04000rpm_r1.csv: f736d387ac36c3dbce7c39296e32c0a186a82cc148e47d7df9e4d291efcd44ab
  skull_and_forehead_04000rpm_r1.force.csv: 9ef8c6e27d93de20793e97069975862e0da37bd9b40ef9cbd2ee819a27e57a27
  skull_and_forehead_04000rpm_r2.csv: dd47352fbd32f0addaa2af19c9a1bf553e4da229bdafa50cfc3010f96d8985e6
  skull_and_forehead_04000rpm_r2.force.csv: d398f4bc9b32d9d378e959ebb2b407eba7e8899e7ec04635abcc7a16537861c0
  skull_and_forehead_05000rpm_r1.csv: eb246a78da03de7ab477701605a0af967db5f8a2860a9e061e89d54fd9e46db2
  skull_and_forehead_05000rpm_r1.force.csv: 0012b38dbbea8da141b10694695f4801bbba44c495462c31b5ba73cd20d2c9b9
  skull_and_forehead_05000rpm_r2.csv: f9b540e4525206e4c8abc8136237fbae2ba13055279da95ec972ff2272d5173d
  skull_and_forehead_05000rpm_r2.force.csv: dc1093fcfd2b8d4a032c6d88a85e25cddb110d4f6531520ea53eab65675aa317
  skull_and_forehead_06000rpm_r1.csv: 42e45bfae6d7ab10bf23e4e4542bd33e64b1dae1f97aa98399b1d9cb030a3bed
  skull_and_forehead_06000rpm_r1.force.csv: da6b8001bc178bd2a466ed34662014ad6b145adfea3b29de36129936b4dbe602
  skull_and_forehead_06000rpm_r2.csv: cd1086d3de523be3b698dd3b6fac57d342a49a93c7bdc5e7f1a520fa40221189
  skull_and_forehead_06000rpm_r2.force.csv: c8b834d8f29d818ab70b49a6c9e6f8ce96a2e2d6adcc67a0ae2a71739d5e99d4
overall:
  limiting_region: skull_and_forehead
  regions_not_assessed:
  - face
  - neck
  - back_and_shoulders
  - pelvis
  - upper_arms_and_elbow_joints
  - lower_arms_and_wrist_joints
  - hands_and_fingers
  - thighs_and_knees
  - lower_legs
  status: bounded
  verdict: FAIL
regions:
  abdomen:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
  chest:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
  skull_and_forehead:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
rejected: []
trials:
  abdomen_02000rpm_r1: PASS 1 impact(s)
  abdomen_02000rpm_r2: PASS 1 impact(s)
  abdomen_03000rpm_r1: NOT ASSESSED 2 impact(s)
  abdomen_03000rpm_r2: PASS 1 impact(s)
  abdomen_04000rpm_r1: PASS 1 impact(s)
  abdomen_04000rpm_r2: NOT ASSESSED 2 impact(s)
  abdomen_05000rpm_r1: NOT ASSESSED 2 impact(s)
  abdomen_05000rpm_r2: PASS 2 impact(s)
  abdomen_06000rpm_r1: FAIL 2 impact(s)
  abdomen_06000rpm_r2: FAIL 1 impact(s)
  chest_02000rpm_r1: PASS 2 impact(s)
  chest_02000rpm_r2: PASS 2 impact(s)
  chest_03000rpm_r1: PASS 2 impact(s)
  chest_03000rpm_r2: PASS 2 impact(s)
  chest_04000rpm_r1: FAIL 2 impact(s)
  chest_04000rpm_r2: FAIL 2 impact(s)
  chest_05000rpm_r1: FAIL 1 impact(s)
  chest_05000rpm_r2: FAIL 2 impact(s)
  chest_06000rpm_r1: FAIL 1 impact(s)
  chest_06000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_02000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_02000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_03000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_03000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_04000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_04000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_05000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_05000rpm_r2: FAIL 1 impact(s)
  skull_and_forehead_06000rpm_r1: FAIL 1 impact(s)
  skull_and_forehead_06000rpm_r2: FAIL 1 impact(s)
