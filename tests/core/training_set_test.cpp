#include <catch2/catch.hpp>

#include <limits>

#include "ebnn/error.hpp"
#include "ebnn/training_set.hpp"

TEST_CASE("training sets check shapes and refuse NaN or infinity") {
    ebnn::TrainingSet data;
    data.inputs = ebnn::Matrix::Zero(3, 4);
    data.targets = ebnn::Matrix::Zero(2, 4);
    CHECK_NOTHROW(data.validate(3, 2));
    CHECK_THROWS_AS(data.validate(4, 2), ebnn::DimensionError);

    data.allocate_slopes();
    REQUIRE(data.slopes.rows() == 6);
    data.slope(2)(1, 2) = 5.0;  // S_2 is 2 x 3, column-major in column 2
    CHECK(data.slopes(1 + 2 * 2, 2) == 5.0);
    CHECK_NOTHROW(data.validate(3, 2));

    data.slope_weights[1] = -1.0;
    CHECK_THROWS_AS(data.validate(3, 2), ebnn::NumericalError);
    data.slope_weights[1] = 0.0;
    data.targets(1, 3) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(data.validate(3, 2, "replay"), Catch::Matchers::Contains("replay") &&
                                                         Catch::Matchers::Contains("example 3"));
}
