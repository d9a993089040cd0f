# bench_dataset: the dataset plugin's per-image costs on a 1920x1080 Kinect v2 colour frame: each
# augmentation step, boxes from rotated masks, and the JPEG encoding voc_writer does per image.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(bench_dataset bench_dataset.cpp)
target_link_libraries(bench_dataset PRIVATE pipekit_dataset_core opencv_imgcodecs benchmark::benchmark)
