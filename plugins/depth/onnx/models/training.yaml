command: train.py /work/dn/data /work/dn/run1 --steps 4000 --seed 1
seed: 1
steps: 4000
batch: 4
width: 16
lr: 0.0002
adv_weight: 0.01
threads: 2
train_pairs: 960
input:
  width_px: 320
  height_px: 256
  normalize: unit
  output: depth
  output_scale_mm: 100.0
parameters: 1042865
seconds: 3856.6
torch: 1.13.0a0
numpy: 1.24.2
python: 3.11.2
machine: 2 cores, x86_64, Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
curve:
- step: 50
  l1_log: 0.288
  adv: 1.3786
  disc: 0.4994
  seconds: 46.6
- step: 100
  l1_log: 0.17294
  adv: 0.9448
  disc: 0.4916
  seconds: 94.0
- step: 150
  l1_log: 0.19801
  adv: 1.4621
  disc: 0.3342
  seconds: 141.0
- step: 200
  l1_log: 0.12495
  adv: 0.977
  disc: 0.5113
  seconds: 189.1
- step: 250
  l1_log: 0.15702
  adv: 1.423
  disc: 0.3478
  seconds: 234.3
- step: 300
  l1_log: 0.14664
  adv: 1.5649
  disc: 0.3431
  seconds: 280.9
- step: 350
  l1_log: 0.15362
  adv: 1.7605
  disc: 0.2491
  seconds: 328.9
- step: 400
  l1_log: 0.16898
  adv: 1.4032
  disc: 0.3618
  seconds: 376.0
- step: 450
  l1_log: 0.13929
  adv: 1.016
  disc: 0.5671
  seconds: 423.9
- step: 500
  l1_log: 0.17871
  adv: 1.2079
  disc: 0.2868
  seconds: 472.2
- step: 550
  l1_log: 0.13578
  adv: 1.0749
  disc: 0.6805
  seconds: 519.0
- step: 600
  l1_log: 0.14524
  adv: 1.193
  disc: 0.351
  seconds: 563.2
- step: 650
  l1_log: 0.20531
  adv: 2.0288
  disc: 0.3014
  seconds: 607.1
- step: 700
  l1_log: 0.13048
  adv: 0.8376
  disc: 0.653
  seconds: 653.2
- step: 750
  l1_log: 0.14639
  adv: 1.1621
  disc: 0.395
  seconds: 697.4
- step: 800
  l1_log: 0.14203
  adv: 1.5051
  disc: 0.2718
  seconds: 742.3
- step: 850
  l1_log: 0.1374
  adv: 1.3499
  disc: 0.5098
  seconds: 788.3
- step: 900
  l1_log: 0.18657
  adv: 1.7062
  disc: 0.1874
  seconds: 834.9
- step: 950
  l1_log: 0.17237
  adv: 1.4304
  disc: 0.413
  seconds: 880.7
- step: 1000
  l1_log: 0.13413
  adv: 1.5947
  disc: 0.5278
  seconds: 929.0
- step: 1050
  l1_log: 0.14015
  adv: 1.231
  disc: 0.254
  seconds: 979.6
- step: 1100
  l1_log: 0.11704
  adv: 0.5194
  disc: 0.8574
  seconds: 1026.8
- step: 1150
  l1_log: 0.13608
  adv: 1.5002
  disc: 0.2275
  seconds: 1076.4
- step: 1200
  l1_log: 0.11673
  adv: 1.1593
  disc: 0.32
  seconds: 1124.2
- step: 1250
  l1_log: 0.11298
  adv: 0.746
  disc: 0.7235
  seconds: 1169.5
- step: 1300
  l1_log: 0.12148
  adv: 1.3312
  disc: 0.3379
  seconds: 1214.1
- step: 1350
  l1_log: 0.14591
  adv: 1.7446
  disc: 0.3414
  seconds: 1258.5
- step: 1400
  l1_log: 0.13245
  adv: 2.1594
  disc: 0.1644
  seconds: 1305.5
- step: 1450
  l1_log: 0.13628
  adv: 1.4672
  disc: 0.2903
  seconds: 1351.8
- step: 1500
  l1_log: 0.15937
  adv: 0.8844
  disc: 0.5172
  seconds: 1399.6
- step: 1550
  l1_log: 0.10029
  adv: 0.6107
  disc: 0.7248
  seconds: 1451.8
- step: 1600
  l1_log: 0.13289
  adv: 1.3778
  disc: 0.5128
  seconds: 1501.8
- step: 1650
  l1_log: 0.12683
  adv: 1.1152
  disc: 0.5071
  seconds: 1547.5
- step: 1700
  l1_log: 0.15511
  adv: 2.4606
  disc: 0.1369
  seconds: 1593.4
- step: 1750
  l1_log: 0.11283
  adv: 1.3918
  disc: 0.9049
  seconds: 1641.7
- step: 1800
  l1_log: 0.13326
  adv: 2.1061
  disc: 0.2223
  seconds: 1695.0
- step: 1850
  l1_log: 0.11548
  adv: 1.3798
  disc: 0.3368
  seconds: 1746.3
- step: 1900
  l1_log: 0.12911
  adv: 1.4188
  disc: 0.5669
  seconds: 1796.8
- step: 1950
  l1_log: 0.112
  adv: 1.6412
  disc: 0.3119
  seconds: 1852.6
- step: 2000
  l1_log: 0.14882
  adv: 1.1711
  disc: 0.4926
  seconds: 1902.5
- step: 2050
  l1_log: 0.13656
  adv: 1.6314
  disc: 0.3705
  seconds: 1953.1
- step: 2100
  l1_log: 0.11235
  adv: 1.5759
  disc: 0.6471
  seconds: 2003.2
- step: 2150
  l1_log: 0.10305
  adv: 1.8593
  disc: 1.3519
  seconds: 2051.6
- step: 2200
  l1_log: 0.1409
  adv: 1.1234
  disc: 0.6083
  seconds: 2101.9
- step: 2250
  l1_log: 0.12268
  adv: 1.1963
  disc: 0.4285
  seconds: 2151.7
- step: 2300
  l1_log: 0.12267
  adv: 1.4366
  disc: 0.1846
  seconds: 2201.7
- step: 2350
  l1_log: 0.13793
  adv: 1.5455
  disc: 0.4049
  seconds: 2247.2
- step: 2400
  l1_log: 0.13689
  adv: 1.8543
  disc: 0.167
  seconds: 2292.1
- step: 2450
  l1_log: 0.10379
  adv: 1.0325
  disc: 0.4928
  seconds: 2337.5
- step: 2500
  l1_log: 0.15067
  adv: 1.8631
  disc: 0.1113
  seconds: 2386.1
- step: 2550
  l1_log: 0.10341
  adv: 1.1495
  disc: 0.5035
  seconds: 2436.2
- step: 2600
  l1_log: 0.10806
  adv: 1.1667
  disc: 0.443
  seconds: 2486.5
- step: 2650
  l1_log: 0.14619
  adv: 1.461
  disc: 0.2
  seconds: 2534.6
- step: 2700
  l1_log: 0.11004
  adv: 1.505
  disc: 0.4865
  seconds: 2589.0
- step: 2750
  l1_log: 0.10722
  adv: 1.062
  disc: 0.3246
  seconds: 2636.3
- step: 2800
  l1_log: 0.11758
  adv: 1.563
  disc: 0.2506
  seconds: 2683.6
- step: 2850
  l1_log: 0.10014
  adv: 1.268
  disc: 0.361
  seconds: 2732.0
- step: 2900
  l1_log: 0.12345
  adv: 1.0545
  disc: 0.4672
  seconds: 2780.7
- step: 2950
  l1_log: 0.10822
  adv: 1.4556
  disc: 0.4376
  seconds: 2832.2
- step: 3000
  l1_log: 0.1199
  adv: 1.6667
  disc: 0.2147
  seconds: 2884.1
- step: 3050
  l1_log: 0.11467
  adv: 0.768
  disc: 0.4996
  seconds: 2932.9
- step: 3100
  l1_log: 0.143
  adv: 1.2821
  disc: 0.2461
  seconds: 2981.1
- step: 3150
  l1_log: 0.10264
  adv: 1.3745
  disc: 0.3691
  seconds: 3030.5
- step: 3200
  l1_log: 0.11733
  adv: 1.9002
  disc: 0.3021
  seconds: 3077.5
- step: 3250
  l1_log: 0.10314
  adv: 1.0047
  disc: 0.4913
  seconds: 3122.5
- step: 3300
  l1_log: 0.10557
  adv: 1.3045
  disc: 0.5289
  seconds: 3168.5
- step: 3350
  l1_log: 0.12183
  adv: 1.1626
  disc: 0.629
  seconds: 3220.9
- step: 3400
  l1_log: 0.09577
  adv: 0.7811
  disc: 0.7186
  seconds: 3269.8
- step: 3450
  l1_log: 0.11007
  adv: 1.3621
  disc: 0.4066
  seconds: 3317.8
- step: 3500
  l1_log: 0.09567
  adv: 0.8798
  disc: 0.7927
  seconds: 3369.0
- step: 3550
  l1_log: 0.15359
  adv: 0.9413
  disc: 0.7933
  seconds: 3421.3
- step: 3600
  l1_log: 0.11743
  adv: 1.2364
  disc: 0.2755
  seconds: 3471.8
- step: 3650
  l1_log: 0.10292
  adv: 1.7579
  disc: 0.4026
  seconds: 3525.9
- step: 3700
  l1_log: 0.11546
  adv: 1.0743
  disc: 0.348
  seconds: 3574.1
- step: 3750
  l1_log: 0.08498
  adv: 0.9146
  disc: 0.5307
  seconds: 3620.8
- step: 3800
  l1_log: 0.08683
  adv: 0.8051
  disc: 0.4154
  seconds: 3668.0
- step: 3850
  l1_log: 0.10778
  adv: 1.6571
  disc: 0.4197
  seconds: 3716.7
- step: 3900
  l1_log: 0.07856
  adv: 0.9926
  disc: 0.742
  seconds: 3763.1
- step: 3950
  l1_log: 0.08503
  adv: 1.1197
  disc: 0.5837
  seconds: 3808.9
- step: 4000
  l1_log: 0.11294
  adv: 0.7348
  disc: 0.3679
  seconds: 3856.6
