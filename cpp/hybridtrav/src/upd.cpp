// UPD with PCL normals and KdTreeFLANN radius search (see upd.hpp).
#include "hybridtrav/upd.hpp"

#include <pcl/common/common.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const Eigen::Ref<const PointMatrix>& points) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->resize(static_cast<std::size_t>(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
        if (!points.row(i).allFinite()) {
            throw std::invalid_argument("points[" + std::to_string(i) + "] is not finite; remove NaN/inf points first");
        }
        (*cloud)[static_cast<std::size_t>(i)] = pcl::PointXYZ(points(i, 0), points(i, 1), points(i, 2));
    }
    return cloud;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr downsample(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, double leaf) {
    if (leaf <= 0) return cloud;
    Eigen::Vector4f low, high;
    pcl::getMinMax3D(*cloud, low, high);
    // PCL's VoxelGrid indexes voxels with 32-bit integers and silently skips filtering beyond that.
    const double voxels = (std::floor((high.x() - low.x()) / leaf) + 1) * (std::floor((high.y() - low.y()) / leaf) + 1) *
                          (std::floor((high.z() - low.z()) / leaf) + 1);
    if (voxels > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
        throw std::invalid_argument("UpdConfig.voxel_size " + std::to_string(leaf) +
                                    " m is too small for a cloud of this extent (more than 2^31 voxels)");
    }
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
    auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    grid.filter(*out);
    return out;
}

}  // namespace

void UpdConfig::validate() const {
    if (!(voxel_size >= 0) || !std::isfinite(voxel_size)) {
        throw std::invalid_argument("UpdConfig.voxel_size must be >= 0 (0 = no downsampling), got " +
                                    std::to_string(voxel_size));
    }
    if (!(normal_radius > 0) || !std::isfinite(normal_radius)) {
        throw std::invalid_argument("UpdConfig.normal_radius must be > 0, got " + std::to_string(normal_radius));
    }
    if (!(descriptor_radius > 0) || !std::isfinite(descriptor_radius)) {
        throw std::invalid_argument("UpdConfig.descriptor_radius must be > 0, got " + std::to_string(descriptor_radius));
    }
    if (!viewpoint.allFinite()) throw std::invalid_argument("UpdConfig.viewpoint must be finite");
}

UpdResult compute_upd(const Eigen::Ref<const PointMatrix>& points, const UpdConfig& config) {
    config.validate();
    if (points.rows() == 0) throw std::invalid_argument("points is empty; UPD needs at least one point");
    const auto cloud = downsample(to_cloud(points), config.voxel_size);
    const std::size_t n = cloud->size();

    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;  // single-threaded on purpose
    estimation.setInputCloud(cloud);
    estimation.setSearchMethod(tree);
    estimation.setRadiusSearch(config.normal_radius);
    const Eigen::Vector3f viewpoint = config.orient_to_viewpoint ? config.viewpoint : Eigen::Vector3f::Zero();
    estimation.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
    pcl::PointCloud<pcl::Normal> normals;
    estimation.compute(normals);

    UpdResult result;
    result.points.resize(static_cast<Eigen::Index>(n), 3);
    result.normals.resize(static_cast<Eigen::Index>(n), 3);
    for (std::size_t i = 0; i < n; ++i) {
        const auto row = static_cast<Eigen::Index>(i);
        result.points.row(row) << (*cloud)[i].x, (*cloud)[i].y, (*cloud)[i].z;
        Eigen::Vector3f normal((normals)[i].normal_x, (normals)[i].normal_y, (normals)[i].normal_z);
        // Summing normals only means something when they share one orientation: flip to +z
        // (PCL has already flipped towards the viewpoint in the other mode).
        if (!config.orient_to_viewpoint && normal.z() < 0) normal = -normal;
        result.normals.row(row) = normal.transpose();
    }

    result.zeta.resize(static_cast<Eigen::Index>(n));
    result.theta.resize(static_cast<Eigen::Index>(n));
    result.neighbours.resize(static_cast<Eigen::Index>(n));
    // The same tree (pcl::search::KdTree wraps KdTreeFLANN) serves the descriptor's radius search.
    std::vector<int> indices;
    std::vector<float> squared_distances;
    for (std::size_t i = 0; i < n; ++i) {
        tree->radiusSearch((*cloud)[i], config.descriptor_radius, indices, squared_distances);
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int k = 0;
        for (const int j : indices) {
            const Eigen::Vector3f normal = result.normals.row(j).transpose();
            if (!normal.allFinite()) continue;
            sum += normal;
            ++k;
        }
        const auto row = static_cast<Eigen::Index>(i);
        const float length = sum.norm();
        result.neighbours(row) = k;
        result.zeta(row) = k > 0 ? length / static_cast<float>(k) : kNaN;
        result.theta(row) = (k > 0 && length > 0) ? std::acos(std::max(-1.0f, std::min(1.0f, sum.z() / length))) : kNaN;
    }
    return result;
}

void rasterize_upd(GridMap& map, const UpdResult& upd, const BelloneConfig& bellone) {
    bellone.validate();
    const int rows = map.rows();
    const int cols = map.cols();
    std::vector<double> zeta_sum(map.geometry().cell_count(), 0.0), theta_sum(zeta_sum.size(), 0.0);
    std::vector<int> count(zeta_sum.size(), 0);
    for (Eigen::Index i = 0; i < upd.points.rows(); ++i) {
        if (std::isnan(upd.zeta(i)) || std::isnan(upd.theta(i))) continue;
        const auto cell = index_of(map.geometry(), {upd.points(i, 0), upd.points(i, 1)});
        if (!cell) continue;
        const std::size_t k = static_cast<std::size_t>(cell->row) * cols + cell->col;
        zeta_sum[k] += upd.zeta(i);
        theta_sum[k] += upd.theta(i);
        ++count[k];
    }
    for (const char* name : {"upd_zeta", "upd_theta"}) {
        if (!map.has_layer(name)) map.add_layer(name);
    }
    LayerMatrix& zeta = map.layer("upd_zeta");
    LayerMatrix& theta = map.layer("upd_theta");
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const std::size_t k = static_cast<std::size_t>(r) * cols + c;
            zeta(r, c) = count[k] ? static_cast<float>(zeta_sum[k] / count[k]) : kNaN;
            theta(r, c) = count[k] ? static_cast<float>(theta_sum[k] / count[k]) : kNaN;
        }
    }
    compute_bellone_cost(map, BelloneMethod::upd, bellone);
}

}  // namespace hybridtrav
