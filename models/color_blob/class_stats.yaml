# color_blob_detector's class statistics: per class, mean and standard deviation of the blob features
# (L*a*b* in OpenCV's 8-bit scale, log of box height / width), and the table colour used to segment.
# Written by color-blob-stats from the 'train' set of a pipelines/make_dataset.yaml dataset
# (2826 images, 16191 non-difficult boxes); do not edit by hand:
#   color-blob-stats --voc datasets/sim_voc/VOCdevkit/VOC2007 --set train --out models/color_blob/class_stats.yaml
table: {bgr: [230, 205, 165], hue_tol_deg: 12, sat_tol: 0.18, min_value: 0.35}
downscale: 2
open_px: 2
features: [L_mean, a_mean, b_mean, L_std, a_std, b_std, log_aspect]
classes:
  - {id: 1, label: pepsi_can, samples: 900,
     mean: [71.3442, 143.7468, 117.1871, 60.2200, 13.7319, 21.4512, 0.5552],
     stddev: [8.4278, 2.3623, 3.6043, 2.7949, 1.2975, 1.7463, 0.1317]}
  - {id: 2, label: coffee_can, samples: 720,
     mean: [95.5767, 130.9381, 137.5880, 51.5850, 4.6801, 7.5347, 0.7256],
     stddev: [4.0910, 1.7469, 2.3446, 3.1780, 2.4248, 2.5353, 0.1302]}
  - {id: 3, label: energy_drink_can, samples: 693,
     mean: [84.1954, 132.6732, 117.8653, 54.9593, 5.3951, 11.0045, 0.7750],
     stddev: [7.5289, 1.5024, 3.8665, 3.7556, 2.2876, 2.7890, 0.1495]}
  - {id: 4, label: coke_can, samples: 864,
     mean: [98.9708, 146.7420, 138.1782, 54.1180, 18.2231, 12.6465, 0.5412],
     stddev: [5.0424, 2.2391, 2.2560, 2.4790, 1.0534, 1.3493, 0.1286]}
  - {id: 5, label: water_bottle, samples: 819,
     mean: [71.3224, 138.1913, 104.4580, 31.6833, 9.0738, 19.8867, 1.0530],
     stddev: [12.8732, 4.0908, 12.1695, 11.3032, 3.7860, 8.4300, 0.1472]}
  - {id: 6, label: green_tea_bottle, samples: 774,
     mean: [96.9267, 113.5107, 141.7311, 40.9337, 15.7225, 10.6088, 1.0658],
     stddev: [6.7420, 4.1872, 3.5797, 3.6218, 2.9612, 3.6811, 0.1538]}
  - {id: 7, label: cola_bottle, samples: 756,
     mean: [39.9105, 143.7196, 137.6226, 37.4627, 17.5374, 12.9727, 1.0444],
     stddev: [10.8632, 2.8138, 3.4123, 9.6936, 1.4860, 2.8480, 0.1556]}
  - {id: 8, label: yogurt_drink_bottle, samples: 819,
     mean: [110.5108, 143.1127, 129.7246, 34.0059, 13.4314, 7.1143, 0.9944],
     stddev: [5.6702, 2.0126, 4.4484, 4.6974, 1.4963, 4.8867, 0.1615]}
  - {id: 9, label: sports_drink_bottle, samples: 801,
     mean: [94.2516, 132.4882, 109.6289, 45.5429, 6.7166, 19.7695, 1.0351],
     stddev: [6.9929, 2.7182, 6.6029, 4.5501, 3.4553, 3.8053, 0.1538]}
  - {id: 10, label: juice_box, samples: 738,
     mean: [89.9716, 118.0601, 155.6896, 30.7750, 16.4688, 13.8724, 0.6664],
     stddev: [5.3196, 6.2129, 5.2153, 5.3809, 3.6851, 4.2830, 0.1849]}
  - {id: 11, label: milk_box, samples: 639,
     mean: [116.0747, 131.7707, 120.0296, 58.0557, 6.5425, 15.5033, 0.6552],
     stddev: [8.3843, 1.5529, 3.6421, 2.5242, 2.1440, 2.5563, 0.1761]}
  - {id: 12, label: tea_box, samples: 990,
     mean: [81.9276, 144.0687, 151.8979, 34.5750, 11.9272, 12.2179, 0.6689],
     stddev: [7.1314, 2.4013, 3.7841, 6.3497, 3.3672, 3.3870, 0.1764]}
  - {id: 13, label: waisted_cup, samples: 819,
     mean: [101.5359, 140.5703, 117.8618, 48.9537, 11.1593, 12.0845, 0.6706],
     stddev: [6.2208, 1.7690, 3.7326, 4.9248, 1.8645, 3.2479, 0.1277]}
  - {id: 14, label: soy_sauce_bottle, samples: 873,
     mean: [60.6990, 132.9819, 144.4197, 52.6589, 11.0971, 18.2320, 1.0313],
     stddev: [7.4989, 2.4897, 3.5441, 4.1990, 2.2474, 1.9399, 0.1509]}
  - {id: 15, label: juice_bottle, samples: 882,
     mean: [95.8966, 128.6866, 159.1907, 36.1522, 18.7523, 16.4074, 0.9264],
     stddev: [5.0389, 2.4368, 3.4606, 4.4764, 1.1136, 3.5791, 0.1217]}
  - {id: 16, label: ketchup_bottle, samples: 729,
     mean: [90.5635, 148.8279, 141.7108, 49.1469, 18.3057, 14.4657, 1.0380],
     stddev: [6.1861, 2.2729, 3.3449, 3.5231, 1.2816, 2.2557, 0.1580]}
  - {id: 17, label: milk_tea_bottle, samples: 909,
     mean: [90.4025, 134.2791, 141.9533, 38.0162, 6.4456, 7.8741, 0.8581],
     stddev: [6.4713, 2.0489, 3.6390, 4.6565, 2.7867, 3.8447, 0.1381]}
  - {id: 18, label: large_water_bottle, samples: 801,
     mean: [77.5253, 134.8333, 106.1209, 32.4850, 8.0593, 18.5033, 0.9872],
     stddev: [13.7407, 3.6564, 11.3970, 10.8132, 4.3804, 7.8467, 0.1347]}
  - {id: 19, label: biscuit_box, samples: 900,
     mean: [93.0903, 147.3663, 161.4092, 39.9252, 15.7580, 15.4440, 0.3684],
     stddev: [5.7836, 1.8736, 3.1705, 4.1368, 2.6404, 2.5446, 0.1711]}
  - {id: 20, label: noodle_cup, samples: 765,
     mean: [117.4457, 136.7554, 135.4914, 50.4097, 14.7036, 11.0516, 0.4896],
     stddev: [5.2512, 1.7839, 2.8085, 2.6592, 1.3331, 1.9631, 0.1125]}
