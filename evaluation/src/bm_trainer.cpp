#include "bmds/evaluation/bm_trainer.hpp"

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/trainer/train.hpp"

namespace bmds::evaluation {

BmTrainer make_bm_trainer(const trainer::TrainParameters& params) {
  return [params](const trainer::Demonstrations& demos) -> std::unique_ptr<MotionModel> {
    return std::make_unique<BmModel>(trainer::train(demos, params).model);
  };
}

}  // namespace bmds::evaluation
