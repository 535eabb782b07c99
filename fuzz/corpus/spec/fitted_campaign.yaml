gyrocal_spec: 1
gyro:
  model: ""
  serial: ""
T_ref_C: 25
full_scale_deg_s: 300
parameters:
  eps_K_ppm:
    value: 2001.7353444469525
    sigma: 3.340409018734216
  bias_deg_h:
    value: 5.387229445617029
    sigma: 0.5588646353786922
  theta_x_mrad:
    value: 4.999070919483825
    sigma: 0.003290664210959796
  theta_y_mrad:
    value: -5.002457538358481
    sigma: 0.003190754736579602
  eps_K_T1_ppm_per_C:
    value: -0.2256856956498295
    sigma: 0.18001645483761664
  eps_K_asym_ppm:
    value: -1.5421684290577546
    sigma: 8.09677159038362
  eps_K_nl2_ppm:
    value: -0.5356919587952702
    sigma: 4.024800754359772
  eps_K_nl3_ppm:
    value: 4.7111132815489505
    sigma: 4.469327811333419
  bias_T1_deg_h_per_C:
    value: 0.007137662162831573
    sigma: 0.05092411819661911
  bias_T2_deg_h_per_C2:
    value: -0.001297930383517356
    sigma: 0.0020331407894719636
  bias_Tdot_deg_h_per_C_min:
    value: -1.3466389899392874
    sigma: 1.0343909642483102
noise:
  Q_arcsec:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
  N_deg_rt_h:
    value: 0.5972664149707175
    sigma: 0.0027438648767983157
    tau_range_s: [0.05, 819.2]
    note: Allan analysis of station drift
  B_deg_h:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
  K_deg_h_rt_h:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
  R_deg_h2:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
  markov_sigma_deg_h:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
  markov_tau_s:
    undetermined: true
    note: not shown by the data (Allan analysis of station drift)
fit:
  residuals: 51
  parameters_estimated: 11
  chi2: 44.52359688205261
  dof: 40
  chi2_per_dof: 1.1130899220513153
  residual_rms_whitened: 0.934350953105769
  sigma_scale: 1
  noise_model: scatter inside each bin (white noise from successive differences)
  loss: none
  solver: "Ceres Solver Report: Iterations: 12, Initial cost: 2.697821e+06, Final cost: 2.226180e+01, Termination: CONVERGENCE"
  stations:
    - id: sf+1
      bins: 1
      residual_deg_h: -2.0275007700024616
      normalized: -0.4255089371941633
      table_rate_deg_s: 1
      temp_C: 25
      reference_rate_deg_h: 3593.363992242541
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf-1
      bins: 1
      residual_deg_h: 2.878907123396857
      normalized: 0.5800587906541328
      table_rate_deg_s: -1
      temp_C: 25
      reference_rate_deg_h: -3606.636007757459
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf+10
      bins: 1
      residual_deg_h: 2.372011934487091
      normalized: 0.4912342639706826
      table_rate_deg_s: 10
      temp_C: 25
      reference_rate_deg_h: 35993.36399224254
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf-10
      bins: 1
      residual_deg_h: -1.0762785706756404
      normalized: -0.21361745356293868
      table_rate_deg_s: -10
      temp_C: 25
      reference_rate_deg_h: -36006.63600775746
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf+100
      bins: 1
      residual_deg_h: -1.9190797199844383
      normalized: -0.3825639918903441
      table_rate_deg_s: 100
      temp_C: 25
      reference_rate_deg_h: 359993.36399224255
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf-100
      bins: 1
      residual_deg_h: -6.237900467589498
      normalized: -1.3097853049535881
      table_rate_deg_s: -100
      temp_C: 25
      reference_rate_deg_h: -360006.63600775745
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf+300
      bins: 1
      residual_deg_h: 0.009468077216297388
      normalized: 0.0019736652678609065
      table_rate_deg_s: 300
      temp_C: 25
      reference_rate_deg_h: 1079993.3639922426
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: sf-300
      bins: 1
      residual_deg_h: -0.0023053649347275496
      normalized: -0.00047398194898590543
      table_rate_deg_s: -300
      temp_C: 25
      reference_rate_deg_h: -1080006.6360077574
      model_bias_deg_h: 5.387229445617029
      rate_table: true
    - id: irx-up+300
      bins: 1
      residual_deg_h: -3.6451522576116986
      normalized: -0.7443710956475555
      table_rate_deg_s: 300
      temp_C: 25
      reference_rate_deg_h: 0.0179882963470512
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: irx-up-300
      bins: 1
      residual_deg_h: -3.5472213271978035
      normalized: -0.7342833776582811
      table_rate_deg_s: -300
      temp_C: 25
      reference_rate_deg_h: -0.0179882963470512
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: iry-up+300
      bins: 1
      residual_deg_h: -3.736915858242355
      normalized: -0.7349000169133503
      table_rate_deg_s: 300
      temp_C: 25
      reference_rate_deg_h: -0.0179882963470512
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: iry-up-300
      bins: 1
      residual_deg_h: -3.540422224565191
      normalized: -0.7153281996523566
      table_rate_deg_s: -300
      temp_C: 25
      reference_rate_deg_h: 0.0179882963470512
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-up
      bins: 1
      residual_deg_h: -2.2871252454203628
      normalized: -0.6688484689344889
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-down
      bins: 1
      residual_deg_h: 0.27345835936163887
      normalized: 0.08367685078565935
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: 6.636007757459086
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-north
      bins: 1
      residual_deg_h: 1.4497543613208634
      normalized: 0.4329164648401277
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: 13.498040369372738
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-south
      bins: 1
      residual_deg_h: 2.350164290200304
      normalized: 0.7074935540748503
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: -13.498040369372738
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-east
      bins: 1
      residual_deg_h: 3.108155735428878
      normalized: 0.9275251776405703
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: 0
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: pos-west
      bins: 1
      residual_deg_h: 3.7816574947883286
      normalized: 1.0998490538969325
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: 0
      model_bias_deg_h: 5.387229445617029
      rate_table: false
    - id: m10+100
      bins: 1
      residual_deg_h: -0.7523045089328662
      normalized: -0.1538275468175181
      table_rate_deg_s: 100
      temp_C: -10
      reference_rate_deg_h: 359993.36399224255
      model_bias_deg_h: 3.5474465501091625
      rate_table: true
    - id: m10-100
      bins: 1
      residual_deg_h: 4.833266128844116
      normalized: 0.980094688500036
      table_rate_deg_s: -100
      temp_C: -10
      reference_rate_deg_h: -360006.63600775745
      model_bias_deg_h: 3.5474465501091625
      rate_table: true
    - id: m10-0
      bins: 1
      residual_deg_h: 0.4229564773062853
      normalized: 0.08639202877963678
      table_rate_deg_s: 0
      temp_C: -10
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 3.5474465501091625
      rate_table: false
    - id: p10+100
      bins: 1
      residual_deg_h: 3.7044762147706933
      normalized: 0.739652774754055
      table_rate_deg_s: 100
      temp_C: 10
      reference_rate_deg_h: 359993.36399224255
      model_bias_deg_h: 4.98813017688315
      rate_table: true
    - id: p10-100
      bins: 1
      residual_deg_h: -3.8220293489284813
      normalized: -0.7747107214008989
      table_rate_deg_s: -100
      temp_C: 10
      reference_rate_deg_h: -360006.63600775745
      model_bias_deg_h: 4.98813017688315
      rate_table: true
    - id: p10-0
      bins: 1
      residual_deg_h: -9.20732190764221
      normalized: -1.977400141798323
      table_rate_deg_s: 0
      temp_C: 10
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 4.98813017688315
      rate_table: false
    - id: p40+100
      bins: 1
      residual_deg_h: -1.936526004341431
      normalized: -0.3934657631700823
      table_rate_deg_s: 100
      temp_C: 40
      reference_rate_deg_h: 359993.36399224255
      model_bias_deg_h: 5.202260041768097
      rate_table: true
    - id: p40-100
      bins: 1
      residual_deg_h: 5.768635949178133
      normalized: 1.196719931496597
      table_rate_deg_s: -100
      temp_C: 40
      reference_rate_deg_h: -360006.63600775745
      model_bias_deg_h: 5.202260041768097
      rate_table: true
    - id: p40-0
      bins: 1
      residual_deg_h: -2.3466727789868385
      normalized: -0.5006987211049307
      table_rate_deg_s: 0
      temp_C: 40
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 5.202260041768097
      rate_table: false
    - id: p60+100
      bins: 1
      residual_deg_h: 0.8114049205905758
      normalized: 0.16587851211432214
      table_rate_deg_s: 100
      temp_C: 60
      reference_rate_deg_h: 359993.36399224255
      model_bias_deg_h: 4.047082901507373
      rate_table: true
    - id: p60-100
      bins: 1
      residual_deg_h: -0.17480393074220046
      normalized: -0.03533946843036114
      table_rate_deg_s: -100
      temp_C: 60
      reference_rate_deg_h: -360006.63600775745
      model_bias_deg_h: 4.047082901507373
      rate_table: true
    - id: p60-0
      bins: 1
      residual_deg_h: -2.902278779519997
      normalized: -0.5918452189642167
      table_rate_deg_s: 0
      temp_C: 60
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 4.047082901507373
      rate_table: false
    - id: ramp-up
      bins: 10
      residual_deg_h: -0.3833559558179593
      normalized: -0.26385395598196076
      table_rate_deg_s: 0
      temp_C: 20.041249999999998
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 3.9627514960281482
      rate_table: false
    - id: ramp-down
      bins: 10
      residual_deg_h: -0.5815449303613126
      normalized: -0.39581378001582734
      table_rate_deg_s: 0
      temp_C: 19.95875
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 6.654369826212117
      rate_table: false
    - id: drift
      bins: 1
      residual_deg_h: 0.573696882299622
      normalized: 0.6783620729940708
      table_rate_deg_s: 0
      temp_C: 25
      reference_rate_deg_h: -6.636007757459086
      model_bias_deg_h: 5.387229445617029
      rate_table: false
  noise_section: Allan analysis of station drift
covariance:
  parameters: [eps_K_ppm, bias_deg_h, theta_x_mrad, theta_y_mrad, eps_K_T1_ppm_per_C, eps_K_asym_ppm, eps_K_nl2_ppm, eps_K_nl3_ppm, bias_T1_deg_h_per_C, bias_T2_deg_h_per_C2, bias_Tdot_deg_h_per_C_min]
  matrix:
    - [11.158332412440888, -0.0033740647435099008, 2.309474241452648e-05, -2.6293320975376697e-05, -0.002413295693383761, 0.4536755478739348, -8.635965900237885, -0.26516386699975303, 2.9228473987219142e-05, 9.47333871447463e-05, 4.311148941952319e-05]
    - [-0.0033740647435099008, 0.31232968067695865, -7.659988237984332e-06, 3.912822758276823e-06, 3.824541771013377e-05, 1.011761573279506, 0.003329361386471953, -0.2128584395287843, 0.003607202923079194, -0.00018293117450945496, -0.0034641303901615304]
    - [2.309474241452648e-05, -7.659988237984332e-06, 1.0828470949291656e-05, -4.1964310934012557e-10, -1.8941206239114807e-08, -1.65400962777269e-05, -8.361877240287812e-05, 1.5677128078724291e-06, -8.913470992459487e-08, 5.918137112821204e-09, 8.687652845901077e-08]
    - [-2.6293320975376697e-05, 3.912822758276823e-06, -4.1964310934012557e-10, 1.0180915789005165e-05, 1.8505119286164484e-08, 6.708765667173607e-06, 8.361049304705225e-05, 2.434344198433718e-08, 4.441341292970383e-08, -3.3247456283385886e-09, -4.3599750253457854e-08]
    - [-0.002413295693383761, 3.824541771013377e-05, -1.8941206239114807e-08, 1.8505119286164484e-08, 0.032405924012303675, 0.0009715518627568244, 0.0024131574368707865, -0.00044999335990104835, 3.927619439541031e-05, 3.745901503790409e-07, -7.67827763085378e-07]
    - [0.4536755478739348, 1.011761573279506, -1.65400962777269e-05, 6.708765667173607e-06, 0.0009715518627568245, 65.5577101868433, -0.534717803292989, -26.004195728953114, 0.018857546248388292, 0.00861781131488045, -0.008566529111887895]
    - [-8.635965900237885, 0.003329361386471953, -8.361877240287812e-05, 8.361049304705225e-05, 0.0024131574368707865, -0.5347178032929889, 16.19902111229499, 0.16716672965168117, -2.9854206817545866e-05, -9.482960662162227e-05, -4.100446005586168e-05]
    - [-0.26516386699975303, -0.2128584395287843, 1.5677128078724291e-06, 2.434344198433718e-08, -0.0004499933599010484, -26.00419572895311, 0.16716672965168122, 19.97489108515837, -0.006046232295238804, -0.004482607310585375, 0.001036619563449579]
    - [2.9228473987219142e-05, 0.003607202923079194, -8.913470992459487e-08, 4.441341292970383e-08, 3.927619439541031e-05, 0.018857546248388292, -2.9854206817545866e-05, -0.006046232295238804, 0.002593265814103233, 5.836277546665083e-07, -8.413107332719887e-05]
    - [9.47333871447463e-05, -0.00018293117450945496, 5.918137112821204e-09, -3.3247456283385886e-09, 3.745901503790409e-07, 0.00861781131488045, -9.482960662162227e-05, -0.004482607310585375, 5.836277546665077e-07, 4.1336614698146795e-06, 3.185459499461819e-06]
    - [4.311148941952319e-05, -0.0034641303901615304, 8.687652845901077e-08, -4.3599750253457854e-08, -7.67827763085378e-07, -0.008566529111887895, -4.100446005586168e-05, 0.001036619563449579, -8.413107332719886e-05, 3.185459499461819e-06, 1.069964666918549]
  unit: products of the parameters' file units
ieee952:
  rate_table_stations: 8
  scale_factor:
    value: 0.9979784128798375
    sigma: 3.002771365793831e-06
    unit: output deg/h per input deg/h (least-squares line, input about IRA)
  scale_factor_error_ppm:
    value: 2025.6822132342922
    sigma: 3.0149490084233044
  line_bias_deg_h: 3.807196316363153
  nonlinearity_ppm:
    value: 1235.3132419020337
    note: largest deviation of a station output from the line, relative to that output; no sigma (a maximum)
  asymmetry_ppm:
    value: -8.936944737284138
    sigma: 7.939941635989785
    note: "(K+ - K-) / mean(K+, K-): positive when the positive-rate scale factor is larger"
provenance:
  plan: testplans/acceptance_campaign.yaml
  data:
    - file: data/campaign/table1_campaign.csv
      sha256: 65b28c59ef85ded6e89974763195af0e8a350e140aabe6ea169453873b6bf4da
      rows: 103200
  gyrocal_version: 0.1.0
  command: gyrocal 0.1.0 fit --plan testplans/acceptance_campaign.yaml --data data/campaign/table1_campaign.csv --out /tmp/f.yaml
  time_utc: 2026-12-12T17:30:23Z
