// UPD with PCL normals and FLANN k-d tree radius search (see upd.hpp).
#include "hybridtrav/upd.hpp"

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/result_set.h>
#include <pcl/common/common.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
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

    // One radius search per point, at the larger of the two radii, serves both the normals and
    // the descriptor (each keeps the neighbours within its own radius). The k-d tree is FLANN's
    // single-index tree with PCL KdTreeFLANN's leaf size, queried directly with one reused
    // result set: pcl::KdTreeFLANN::radiusSearch allocates five vectors and opens an OpenMP
    // region per query, which cost more than the search itself here. Unsorted results: the sums
    // do not depend on the order.
    std::vector<float> xyz(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        xyz[3 * i] = (*cloud)[i].x;
        xyz[3 * i + 1] = (*cloud)[i].y;
        xyz[3 * i + 2] = (*cloud)[i].z;
    }
    const flann::Matrix<float> data(xyz.data(), n, 3);
    flann::KDTreeSingleIndex<flann::L2_Simple<float>> tree(data, flann::KDTreeSingleIndexParams(15));
    tree.buildIndex();
    flann::SearchParams search_params;
    search_params.sorted = false;
    const double search_radius = std::max(config.normal_radius, config.descriptor_radius);
    flann::RadiusResultSet<float> found(static_cast<float>(search_radius * search_radius));  // squared, as L2_Simple
    std::vector<std::size_t> found_indices;
    const float normal_r2 = static_cast<float>(config.normal_radius * config.normal_radius);
    const float descriptor_r2 = static_cast<float>(config.descriptor_radius * config.descriptor_radius);
    std::vector<std::size_t> offsets(n + 1, 0);
    std::vector<int> neighbours;
    std::vector<float> squared;
    neighbours.reserve(n * 16);
    squared.reserve(n * 16);
    std::vector<int> near;
    std::vector<float> distances;

    UpdResult result;
    result.points.resize(static_cast<Eigen::Index>(n), 3);
    result.normals.resize(static_cast<Eigen::Index>(n), 3);
    const Eigen::Vector4f viewpoint(config.viewpoint.x(), config.viewpoint.y(), config.viewpoint.z(), 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const pcl::PointXYZ& p = (*cloud)[i];
        found.clear();
        tree.findNeighbors(found, &xyz[3 * i], search_params);
        const std::size_t count = found.size();
        found_indices.resize(count);
        distances.resize(count);
        if (count > 0) found.copy(found_indices.data(), distances.data(), count, false);
        near.clear();
        for (std::size_t j = 0; j < count; ++j) {
            const int index = static_cast<int>(found_indices[j]);
            if (distances[j] <= normal_r2) near.push_back(index);
            neighbours.push_back(index);
            squared.push_back(distances[j]);
        }
        offsets[i + 1] = neighbours.size();
        // PCL's normal estimation for one point (what pcl::NormalEstimation runs per point):
        // PCA of the neighbours' covariance; NaN with fewer than 3 neighbours.
        Eigen::Vector4f plane;
        float curvature = 0;
        Eigen::Vector3f normal = Eigen::Vector3f::Constant(kNaN);
        if (near.size() >= 3 && pcl::computePointNormal(*cloud, near, plane, curvature)) {
            // Summing normals only means something when they share one orientation.
            if (config.orient_to_viewpoint) {
                pcl::flipNormalTowardsViewpoint(p, viewpoint.x(), viewpoint.y(), viewpoint.z(), plane);
            } else if (plane.z() < 0) {
                plane = -plane;  // towards +z
            }
            normal = plane.head<3>();
        }
        const auto row = static_cast<Eigen::Index>(i);
        result.points.row(row) << p.x, p.y, p.z;
        result.normals.row(row) = normal.transpose();
    }

    result.zeta.resize(static_cast<Eigen::Index>(n));
    result.theta.resize(static_cast<Eigen::Index>(n));
    result.neighbours.resize(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int k = 0;
        for (std::size_t j = offsets[i]; j < offsets[i + 1]; ++j) {
            if (squared[j] > descriptor_r2) continue;
            const Eigen::Vector3f normal = result.normals.row(neighbours[j]).transpose();
            if (!normal.allFinite()) continue;  // too few points for a plane there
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
