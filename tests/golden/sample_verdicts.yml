exit_code: 0
inputs:
  abdomen_04000rpm_r1.mcap: fa2d4b776d7ee94bcbc0a4981cf0b8ee8169b43c21944a0e33f62a0ed78c4fa5
  abdomen_04000rpm_r1.pressure.csv: 83f14ecf00cc583420919f211b9987d6a66f74eb6f7ec44ae1e1f0ea807af328
  abdomen_04000rpm_r2.mcap: 7d925dc1e8906bf934db162814b570b9986268ee1f27d96247cb34e2406653dd
  abdomen_04000rpm_r2.pressure.csv: be1536c74c3087dfb5e0c18d91078753af88c2f2421e7f032d3e34a5610ba999
  abdomen_04000rpm_r3.mcap: 1ebdabcf25f3588cc457abfe28a8c29cc63d57f19f1cc25af96128df29e83b63
  abdomen_04000rpm_r3.pressure.csv: 7a3dcf6668e95454c032fde97e708d1a558301d1ea7714ca0c2ab311942a3a39
  abdomen_05700rpm_r1.mcap: 2abdfba91dd09f0661064d06e3cc8404d985e4b966073c83feaee3d734746fcf
  abdomen_05700rpm_r1.pressure.csv: e6a14b86388e3832cf48b241101d92d36bcb80ee0c406c5af1d9b671e8732dc7
  abdomen_05700rpm_r2.mcap: 2864d96f3f722aa3ddd409c736d73b37005389ac2b75bbc46eabacd17c1ebbdb
  abdomen_05700rpm_r2.pressure.csv: a879f399ba8325819d72dcb8cbc063c9e207c890499e4f7eb86e6ffd14a35909
  abdomen_05700rpm_r3.mcap: 9df03219ff2eef518c9262171a75448f47c28113e1f6a7033056d6a50dd612bd
  abdomen_05700rpm_r3.pressure.csv: 9ade5313a31ab5713c183656d9428692c232b207ce195faa79f9d05fb229c05c
  abdomen_07500rpm_r1.mcap: 2f449a977b5bd836f0766c004eaafc2529fd5965312a4bea80cd6da46e4151fc
  abdomen_07500rpm_r1.pressure.csv: 917ad7ab467b64c694ee591867a422cf87efabdb35be23d7ac09c97570f1a066
  abdomen_07500rpm_r2.mcap: 857b884777f58f5966b091715c26f509a17068f4993f9652af08619c44c2c429
  abdomen_07500rpm_r2.pressure.csv: d8c069f1ef77cb3d8811e74b10e6dd1ee1c883a9f62a8b9a9973df589178c324
  abdomen_07500rpm_r3.mcap: 162fc9e510b09868f09e756901d990a324ce7ac07f8b543803abdc9ec1a2a59c
  abdomen_07500rpm_r3.pressure.csv: 55c1c9bdc88d00da0090c7c6cdbd7482fec73d2a6009db81f69a08238ee07120
  campaign.toml: 67175f4f08fb2bce4208a54255365611fb68b5f6192494c9d6f5534398d417d3
  chest_02450rpm_r1.mcap: 95d5bc1157e2e6e28d99cb667af59bfe4073b98047761482690b4753ff95146a
  chest_02450rpm_r1.pressure.csv: a27b766167ef1363f9102db693c47168a0303edb3b8dd51f2ebcc106f54cd9ed
  chest_02450rpm_r2.mcap: 46c7b986538764b049620d74022e3e1cfaea614f9632d03a8b814d478c18c2f4
  chest_02450rpm_r2.pressure.csv: b6637e430030e327fff0d53b0fd6262e2dead13d875b15a1cb24e31ab89c97ea
  chest_02450rpm_r3.mcap: 2c144903d81200811e771975f665241f83f40157e17c34b111e0ee9644662981
  chest_02450rpm_r3.pressure.csv: 9ff8633d1dac14b6ea085d4cd7ddac2b95bffbfed7cd8e98487dc03b8251f3f2
  chest_03500rpm_r1.mcap: 78c95e016e3b37b10db02a4d247b7d85d237f4a73351f2785ba5266da3cea589
  chest_03500rpm_r1.pressure.csv: 4ffb12f64849b2f3199d91c466d28ee8b12fd7cc080c416493f2310103383a52
  chest_03500rpm_r2.mcap: 82bbb109892a94fe715b31928b3c709af1e35a92c15dcfcada72c4d3a363c0aa
  chest_03500rpm_r2.pressure.csv: 6b69c233c7b8030262ada095cf2cce19eee198ea1f0daf5cc867d3fe31f9023e
  chest_03500rpm_r3.mcap: 67f159c44de8d17b2ee6bb21055dfc0c6dd76ce953d095a7de975de518379be9
  chest_03500rpm_r3.pressure.csv: 26bd4f89bf867914bcb0b8b088b26499bea6211bfd8ee99b3030d95dadf9a22a
  chest_04550rpm_r1.mcap: a9184ebeb0b01b9ed8ee026a502dca65aeecdca1c9aa10ff7149cb176aed2b12
  chest_04550rpm_r1.pressure.csv: bdf89ccc8814adc1551a43990bb4ae7fa813923804812766cf41d12075309bbd
  chest_04550rpm_r2.mcap: d064e4e2e0e767b3b20201a34e47d54b95bcf433ab34e4967c233973b0c13858
  chest_04550rpm_r2.pressure.csv: f7d2dba64f477e5753265922c6b7e1a76a3d7bf94e67f3291d475cd26740d629
  chest_04550rpm_r3.mcap: 6c46a677adbed2da383b2bfcfb60cfb1aa5f09a0bb1bd5dc54e8a721993ae354
  chest_04550rpm_r3.pressure.csv: c0e3115eb8059f142a9362336ee61621f7a3cf84cdf614f6fa5652f31e155521
  pelvis_03850rpm_r1.mcap: d5a6611afb166b26e450b322773241edad6faf8bac2e6da76f0c8a8f813c94b5
  pelvis_03850rpm_r1.pressure.csv: 62f5f6e7cef5647f524eed62ba6c228b0e783e4d02a76f1507b3144d44bfac83
  pelvis_03850rpm_r2.mcap: cbeed228bf35ca65ec796a2ec63b10c6f33868a4e306fc60461240698b6afcbd
  pelvis_03850rpm_r2.pressure.csv: 74cb23a50bc31bb49471d2c7c812a43d3e7ab35afe80fd2c69b2cbefcb801984
  pelvis_03850rpm_r3.mcap: 52258a439945577694c32ab70fd96fe5c184825892d7d3c16e61c7ecd5d54c52
  pelvis_03850rpm_r3.pressure.csv: 5ea763c2d73007597b34f1f05656666bb5a3b2084e20021e791f94e34fd21213
  pelvis_05500rpm_r1.mcap: 339e3bfeea6e3792164041b399e98cbb820a296fc61e18258316d65b4a5e7a24
  pelvis_05500rpm_r1.pressure.csv: 46cbbdf5fb48aa086772fdbc1bfc9e40a1494e738f97ed12b9114254a5c91c34
  pelvis_05500rpm_r2.mcap: 69e3a991145ac3e337ac17004a883bf7b66b4734dea3f93845ce18630c19d524
  pelvis_05500rpm_r2.pressure.csv: 0b4878a3d2b251c70e1db74b47e6f71a4f0f745494dd631b49e76b190cdf52a6
  pelvis_05500rpm_r3.mcap: 00b683a33978d7f1a1fb009d47fc4dd4ad877098101cd85c0c10e551d4205bbf
  pelvis_05500rpm_r3.pressure.csv: 3432d92774d2c57980067027c064cc27fa48fef43291e7facfb1792a2e6fdc29
  pelvis_07200rpm_r1.mcap: 2dcd4ccbd8b69c9917c1c6e6ded23351e13c76213d60e1ab0ec7b1de9ad31e79
  pelvis_07200rpm_r1.pressure.csv: 35ff24e21762bdbd4e6e2fb5df273d107c61b6d651b6e054fcf015ae22ed716d
  pelvis_07200rpm_r2.mcap: 6843ee52084611179dda8d5b73013244a76de0df0b47a824ba100197a712998c
  pelvis_07200rpm_r2.pressure.csv: 507d9d420d6a3c3de9d8d9256d4ea49eb2236185d6f33fbba5d6cf189d9f25f5
  pelvis_07200rpm_r3.mcap: 69143fa9dc49238fc7e6459b832703684bb55af31c91b584123caa9be1a873c4
  pelvis_07200rpm_r3.pressure.csv: deaa2e0516beb4753368ff40763a3bbd74d3f96b5d117353540b4dc7e35859c2
  skull_and_forehead_00300rpm_r1.mcap: a27ae2a694beb9d5c81282decc5d3310839f85e8afef54bddcef7d9f14858440
  skull_and_forehead_00300rpm_r1.pressure.csv: 5f651cf78af3a9fc7aba6aba754eb41cc690107b18a873c0641e422dac56004c
  skull_and_forehead_00300rpm_r2.mcap: 2d5cbe0390b1bb34cad76723e5be331a2566d8de4fd29205eb2f6b57121bd4ed
  skull_and_forehead_00300rpm_r2.pressure.csv: b8828713ea79b829a52ca45764b560718097979513d5714a3996a92563486a42
  skull_and_forehead_00300rpm_r3.mcap: a01365f1cfd7a575b08e34a3d1184ea9cd5edb38e8c29861e074ee109df7b7ad
  skull_and_forehead_00300rpm_r3.pressure.csv: e9f15ededf050da13f82e6b5e5556b79648e62bd1212de6a4daafd944ddbc6de
  skull_and_forehead_00400rpm_r1.mcap: d10d4110776f035c42d7ee1ec4dfb70efcd3513a13281239a5be99418ed4657a
  skull_and_forehead_00400rpm_r1.pressure.csv: 593d0b1b0615111c138e88890f1fde17fd8d1367bc9147b295fa2f656b53a97a
  skull_and_forehead_00400rpm_r2.mcap: e89f2a896ad463baca18d898a627c794b4e964809309e98b0b5d684445f0908f
  skull_and_forehead_00400rpm_r2.pressure.csv: e2cb43a8ad84da34617bebca08edc1210933ba526916e7263f8b802e662ffe5a
  skull_and_forehead_00400rpm_r3.mcap: 4140e7dae5e61510b0ee407636af8b76cc31f6cdae182265d20dd3b89f5ecce2
  skull_and_forehead_00400rpm_r3.pressure.csv: d8efa15c5521fe05d8b703244659a1eca98d21d121ebb70bb1ce1de7c8990325
  skull_and_forehead_00500rpm_r1.mcap: 0b4e4053801a498df3906b0fa9e425fd29ab03fec8e0a8e139e654a9e401364c
  skull_and_forehead_00500rpm_r1.pressure.csv: 6d2416ccac42457f3fffa053c618033631843c7d4ae2fc189e6c0bb936e00a68
  skull_and_forehead_00500rpm_r2.mcap: 48aa135ff4735e536564bd8db79b34de80cae6a89e13ddc2a5f0d8f0d3612fb6
  skull_and_forehead_00500rpm_r2.pressure.csv: abadb2e98f46c97e1e7c93396ec99600dad108240bdb9b1ad8ef9fb37a0a1e0b
  skull_and_forehead_00500rpm_r3.mcap: 0e80dc4551303b3ab7c0a170856c42b2798db6419e2858cddab47958d2b583e2
  skull_and_forehead_00500rpm_r3.pressure.csv: b001cc690ce9efe3526140219a123d1d174c6cbb0e3db450b1e910f760864cf9
overall:
  limiting_region: chest
  regions_not_assessed:
  - face
  - neck
  - back_and_shoulders
  - upper_arms_and_elbow_joints
  - lower_arms_and_wrist_joints
  - hands_and_fingers
  - thighs_and_knees
  - lower_legs
  status: bounded
  verdict: PASS
regions:
  abdomen:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    lack_of_fit_passed:
    - true
    - false
    n_trials: 9
    permissible: bounded
    verdict: PASS
  chest:
    allowed: bounded
    chosen_model: origin
    conservative: bounded
    lack_of_fit_passed:
    - true
    - true
    n_trials: 9
    permissible: bounded
    verdict: PASS
  pelvis:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    lack_of_fit_passed:
    - true
    - false
    n_trials: 9
    permissible: bounded
    verdict: PASS
  skull_and_forehead:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    lack_of_fit_passed:
    - true
    - true
    n_trials: 9
    permissible: bounded
    verdict: CHARACTERISED
rejected: []
trials:
  abdomen_04000rpm_r1: PASS 2 impact(s)
  abdomen_04000rpm_r2: PASS 2 impact(s)
  abdomen_04000rpm_r3: PASS 2 impact(s)
  abdomen_05700rpm_r1: PASS 2 impact(s)
  abdomen_05700rpm_r2: FAIL 3 impact(s)
  abdomen_05700rpm_r3: FAIL 3 impact(s)
  abdomen_07500rpm_r1: FAIL 1 impact(s)
  abdomen_07500rpm_r2: FAIL 3 impact(s)
  abdomen_07500rpm_r3: FAIL 3 impact(s)
  chest_02450rpm_r1: PASS 2 impact(s)
  chest_02450rpm_r2: PASS 2 impact(s)
  chest_02450rpm_r3: PASS 2 impact(s)
  chest_03500rpm_r1: FAIL 2 impact(s)
  chest_03500rpm_r2: PASS 2 impact(s)
  chest_03500rpm_r3: FAIL 3 impact(s)
  chest_04550rpm_r1: FAIL 2 impact(s)
  chest_04550rpm_r2: FAIL 2 impact(s)
  chest_04550rpm_r3: FAIL 2 impact(s)
  pelvis_03850rpm_r1: PASS 2 impact(s)
  pelvis_03850rpm_r2: PASS 2 impact(s)
  pelvis_03850rpm_r3: PASS 2 impact(s)
  pelvis_05500rpm_r1: FAIL 2 impact(s)
  pelvis_05500rpm_r2: FAIL 2 impact(s)
  pelvis_05500rpm_r3: FAIL 2 impact(s)
  pelvis_07200rpm_r1: FAIL 1 impact(s)
  pelvis_07200rpm_r2: FAIL 1 impact(s)
  pelvis_07200rpm_r3: FAIL 1 impact(s)
  skull_and_forehead_00300rpm_r1: PASS 2 impact(s)
  skull_and_forehead_00300rpm_r2: PASS 2 impact(s)
  skull_and_forehead_00300rpm_r3: PASS 2 impact(s)
  skull_and_forehead_00400rpm_r1: PASS 2 impact(s)
  skull_and_forehead_00400rpm_r2: PASS 2 impact(s)
  skull_and_forehead_00400rpm_r3: PASS 2 impact(s)
  skull_and_forehead_00500rpm_r1: PASS 2 impact(s)
  skull_and_forehead_00500rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_00500rpm_r3: FAIL 2 impact(s)
