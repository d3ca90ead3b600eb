#include "hybridtrav/point_preprocessing.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace hybridtrav {

PointFilter PointFilter::for_scan(const PreprocessingConfig& config, double sensor_z) {
    PointFilter f;
    f.min_range2 = static_cast<float>(config.min_range * config.min_range);
    f.max_range2 = static_cast<float>(config.max_range * config.max_range);
    const double lo = sensor_z + config.min_height;
    const double hi = sensor_z + config.max_height;
    const double flt_max = std::numeric_limits<float>::max();
    f.min_z = static_cast<float>(std::max(-flt_max, lo));
    f.max_z = static_cast<float>(std::min(flt_max, hi));
    return f;
}

std::size_t count_nonfinite_rows(const float* xyz, std::size_t n) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = xyz + 3 * i;
        bad += !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
    }
    return bad;
}

std::vector<float> voxel_downsample(const float* xyz, std::size_t n, double voxel_size) {
    if (!(std::isfinite(voxel_size) && voxel_size > 0.0)) {
        throw std::invalid_argument("voxel_size must be finite and > 0, got " + std::to_string(voxel_size));
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(n);
    Eigen::Array3f lo = Eigen::Array3f::Constant(std::numeric_limits<float>::max());
    Eigen::Array3f hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = xyz + 3 * i;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
        cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
        lo = lo.min(Eigen::Array3f(p[0], p[1], p[2]));
        hi = hi.max(Eigen::Array3f(p[0], p[1], p[2]));
    }
    std::vector<float> out;
    if (cloud->empty()) return out;
    const Eigen::Array3d cells = ((hi - lo).cast<double>() / voxel_size).floor() + 1.0;
    if (cells.prod() > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
        throw std::invalid_argument("voxel_size " + std::to_string(voxel_size) +
                                    " is too small for the scan's extent (more than 2^31 voxels)");
    }
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const auto leaf = static_cast<float>(voxel_size);
    grid.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<pcl::PointXYZ> filtered;
    grid.filter(filtered);
    out.reserve(filtered.size() * 3);
    for (const auto& p : filtered) {
        out.push_back(p.x);
        out.push_back(p.y);
        out.push_back(p.z);
    }
    return out;
}

}  // namespace hybridtrav
